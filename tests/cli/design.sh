#!/bin/sh
# balloonmc design: the thesis's Table 1 from the JSON, the human table and drawing, bad usage.
. "$BMC_SRCDIR/tests/cli/lib.sh"

# Table 1 of the thesis: maximum volume 1356.3 m3, balloon mass 11.34 kg, lifting gas 3.74 kg,
# total 25.08 kg; each within 2%.
if expect_exit 0 "$BMC_BIN" design -m "$MISSIONS/table1.ini" --json; then
	for kv in volume_m3=1356.3 envelope_mass_kg=11.34 gas_mass_kg=3.74 total_mass_kg=25.08; do
		k=${kv%%=*}
		want=${kv#*=}
		ok=$(json_get "abs(j['$k'] - $want) / $want < 0.02")
		[ "$ok" = True ] || fail "$k = $(json_get "j['$k']"), Table 1 says $want (2%)"
	done
	for k in surface_area_m2 max_radius_m height_m gore_length_m sigma theta0_deg; do
		ok=$(json_get "'$k' in j and j['$k'] > 0")
		[ "$ok" = True ] || fail "the JSON has no positive $k"
	done
	# the lift balance: (rho_air - rho_gas) V = payload + envelope
	ok=$(json_get "abs(j['air_density_kgm3'] * (1 - 287.0531 / j['gas_constant_jkgk']) * j['volume_m3'] - 10 - j['envelope_mass_kg']) < 1e-3")
	[ "$ok" = True ] || fail "the design does not balance its lift"
	ok=$(json_get "len(j['profile_r_m']) == len(j['profile_z_m']) > 20")
	[ "$ok" = True ] || fail "the JSON has no profile"
	n=$(wc -l <"$T/out")
	ok=$("${PYTHON3:-python3}" -c "import json; json.load(open('$T/out')); print('one')")
	[ "$ok" = one ] || fail "stdout is not one JSON object"
	pass "design --json reproduces Table 1 ($n lines)"
fi

# the readable table and the drawing
if expect_exit 0 "$BMC_BIN" design -m "$MISSIONS/table1.ini"; then
	grep -q "maximum volume" "$T/out" || fail "no volume in the human output"
	grep -q "gore length" "$T/out" || fail "no gore length in the human output"
	rows=$(grep -c '^ .*|.*[/\\|_]' "$T/out")
	[ "$rows" -ge 18 ] || fail "the profile drawing has $rows rows, expected about 20"
	pass "design prints a table and a drawing"
fi

# --set overrides: twice the payload with the same film: the lift balance gives
# V = (20 kg + envelope) / (rho_air - rho_gas), more than (20 + 11.34) / (21.34 / 1356.3) / 1.05
if expect_exit 0 "$BMC_BIN" design -m "$MISSIONS/table1.ini" --set balloon.payload_mass_kg=20 --json; then
	ok=$(json_get "j['payload_mass_kg'] == 20 and j['volume_m3'] > (20 + j['envelope_mass_kg']) / (21.34 / 1356.3) / 1.05 and j['envelope_mass_kg'] > 11.34")
	if [ "$ok" = True ]; then pass "design applies --set"; else fail "--set balloon.payload_mass_kg=20 did not change the design"; fi
fi

# bad usage and bad input: exit 2 with a message
expect_exit 2 "$BMC_BIN" design -m "$MISSIONS/table1.ini" --bogus && expect_err "bogus" &&
	pass "an unknown option exits 2"
expect_exit 2 "$BMC_BIN" design -m "$T/no-such-mission.ini" && expect_err "no-such-mission" &&
	pass "a missing mission exits 2"
expect_exit 2 "$BMC_BIN" design -m "$MISSIONS/table1.ini" --set balloon.no_such_key=1 &&
	expect_err "no_such_key" && pass "an unknown key exits 2"
# a film 3e5 times heavier than the payload (Sigma 2.9e4): no natural shape closes (exit 1)
expect_exit 1 "$BMC_BIN" design -m "$MISSIONS/table1.ini" --set balloon.payload_mass_kg=1e-4 \
	--set balloon.film_thickness_m=1e-3 --set balloon.film_density_kgm3=3000 \
	--set balloon.target_altitude_m=60000 &&
	expect_err "too heavy" && pass "an impossible design exits 1"
[ ! -s "$T/out" ] || fail "a failed design printed on stdout"

finish
