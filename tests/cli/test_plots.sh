# The plotting tools (tools/plot_results.py, tools/compare_curves.py) on fabricated run folders.
source "$(dirname "$0")/common.sh"
/usr/bin/python3 "$SRC/tests/data/test_plots.py"
