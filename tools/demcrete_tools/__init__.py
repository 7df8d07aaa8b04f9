"""demcrete's plotting tools; the commands in tools/ are thin wrappers of its modules.

readers          the run's files: summary.json, series.csv, final.csv, damage.csv, sections/, vtk/
figures          matplotlib setup and the figure helpers shared by the plots
plot_common      the plots of every run (energies, link states, damage section)
plot_specimens   the plots of uniaxial, tension and hydrostatic runs
plot_impact      the plots of impact runs, with plot_sections and plot_slab
plots            plot_results.py: the common plots, then the run type's (RUN_TYPE_PLOTS)
impact_runs, compare_impacts   compare_impacts.py
compare_curves   compare_curves.py
impact_tables    rear_face_mass.py and section_states.py: tables of an impact run for the docs
"""
