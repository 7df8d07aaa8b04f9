# Regression digests of the hydrostatic cube and the reference impact, cut short
# (tests/cli/digest_cases.sh): final.csv and series.csv keep their bits, at 1 and
# 2 threads. The slab's packing is cached (cache/packings, or $DEMCRETE_CACHE);
# from an empty cache it is built first, about 2 minutes.
source "$(dirname "$0")/common.sh"
source "$(dirname "$0")/digest_cases.sh"
check_digests "$DEMCRETE" "$SRC" "$WORK" hydrostatic impact-reference || exit 1
echo "2 passed, 0 failed"
