# Regression digests of a short run, the bonded block (tests/cli/digest_cases.sh):
# final.csv and series.csv keep their bits, at 1 and 2 threads. The longer cases
# are in test_digests_long.sh.
source "$(dirname "$0")/common.sh"
source "$(dirname "$0")/digest_cases.sh"
check_digests "$DEMCRETE" "$SRC" "$WORK" bonded-block || exit 1
echo "1 passed, 0 failed"
