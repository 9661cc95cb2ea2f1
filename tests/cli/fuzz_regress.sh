#!/bin/sh
# Inputs the fuzzers found (tests/fuzz/regress/) and broken variants of the seed corpora: each is
# refused with exit status 2 and a message naming the file, never a crash.
. "$BMC_SRCDIR/tests/cli/lib.sh"
R="$BMC_SRCDIR/tests/fuzz/regress"

for f in "$R"/grib/*; do
	[ -f "$f" ] || continue
	expect_exit 2 "$BMC_BIN" wind -w "$f" --at 35,127,1000 && expect_err "$(basename "$f")" &&
		pass "grib regression $(basename "$f")"
done
for f in "$R"/mission/*; do
	[ -f "$f" ] || continue
	expect_exit 2 "$BMC_BIN" design -m "$f" && expect_err "$(basename "$f")" &&
		pass "mission regression $(basename "$f")"
done
for f in "$R"/zones/*; do
	[ -f "$f" ] || continue
	expect_exit 2 "$BMC_BIN" scan -m "$MISSIONS/table1.ini" --set "zones.no_landing=$f" \
		--from 2015-06-30T06:00+09:00 --to 2015-06-30T06:00+09:00 --every 1 &&
		expect_err "$(basename "$f")" && pass "zones regression $(basename "$f")"
done

# A GRIB file cut at every message boundary and in the middle of each message.
G="$BMC_SRCDIR/tests/fuzz/corpus/grib/uvgt250.grib2"
size=$(wc -c <"$G")
for cut in 100 16817 20000 23856 30000 33831 40000; do
	[ "$cut" -lt "$size" ] || continue
	head -c "$cut" "$G" >"$T/cut.grib2"
	expect_exit 2 "$BMC_BIN" wind -w "$T/cut.grib2" --at 35,127,1000 && expect_err "cut.grib2" &&
		pass "GRIB cut at byte $cut"
done
# A message whose length field claims 8 GB: refused before eccodes allocates it.
if command -v "${PYTHON3:-python3}" >/dev/null 2>&1; then
	"${PYTHON3:-python3}" - "$G" "$T/huge.grib2" <<'PYEOF'
import sys
d = bytearray(open(sys.argv[1], "rb").read())
d[16817 + 8:16817 + 16] = (8 << 30).to_bytes(8, "big")
open(sys.argv[2], "wb").write(d)
PYEOF
	expect_exit 2 "$BMC_BIN" wind -w "$T/huge.grib2" --at 35,127,1000 &&
		expect_err "huge.grib2 is truncated or corrupt after 1 GRIB message: the next one \(at byte 16817\) says it is 8589934592 bytes long" &&
		pass "a GRIB length past the end of the file"
fi
finish
