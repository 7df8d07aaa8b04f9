"""demcrete's plotting tools as a package; the commands in tools/ are thin wrappers.

readers      the run's files: summary.json, series.csv, final.csv, damage.csv, sections/, vtk/
figures      matplotlib setup and the figure helpers shared by the plots
plot_common  the plots of every run (energies, link states, damage section)
plot_specimens, plot_impact (with plot_sections, plot_slab)   the plots of each run type
plots        plot_results.py: the common plots, then the run type's (RUN_TYPE_PLOTS)
"""
