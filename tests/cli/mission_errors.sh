#!/bin/sh
# Bad mission files and overrides: exit status 2 and a message that names the file, line or key.
. "$BMC_SRCDIR/tests/cli/lib.sh"

printf '[balloon]\npayload_mass_kg = 10\nfilm_thicknes_m = 2e-5\n' >"$T/unknown.ini"
expect_exit 2 "$BMC_BIN" design -m "$T/unknown.ini" &&
	expect_err "unknown.ini:3: unknown key 'film_thicknes_m' in \[balloon\] \(did you mean 'film_thickness_m'\?\)" &&
	pass "unknown key"

printf '[balloon]\npayload_mass_kg = -10\n' >"$T/negative.ini"
expect_exit 2 "$BMC_BIN" design -m "$T/negative.ini" &&
	expect_err "negative.ini:2: balloon.payload_mass_kg = -10 is out of range; it must be more than 0 and at most 20000" &&
	pass "negative mass"

printf '[launch]\nlatitude = 34.6\ntime = 2015-06-30T06:00\n' >"$T/nooffset.ini"
expect_exit 2 "$BMC_BIN" fly -m "$T/nooffset.ini" &&
	expect_err "nooffset.ini:3: launch.time: the time '2015-06-30T06:00' has no UTC offset" &&
	pass "time without offset"

expect_exit 2 "$BMC_BIN" design -m "$T/missing.ini" &&
	expect_err "missing.ini: the mission file does not exist" &&
	pass "missing file"

expect_exit 2 "$BMC_BIN" design -m "$MISSIONS/table1.ini" --set balloon.free_lift=abc &&
	expect_err "--set balloon.free_lift: balloon.free_lift = 'abc' is not a number" &&
	pass "bad override"

expect_exit 2 "$BMC_BIN" run -m "$MISSIONS/table1.ini" --set uncertainty.members=0 &&
	expect_err "uncertainty.members = 0 is out of range" &&
	pass "override on run"

: >"$T/empty.ini"
expect_exit 2 "$BMC_BIN" design -m "$T/empty.ini" && expect_err "empty.ini: the mission file is empty" &&
	pass "empty file"

expect_exit 2 "$BMC_BIN" design -m "$MISSIONS/table1.ini" --bogus && expect_err "--bogus" &&
	pass "unknown option"

expect_exit 2 "$BMC_BIN" frobnicate && expect_err "'frobnicate' is not a command" && pass "unknown command"

finish
