#!/bin/sh
# Regenerates the time-varying GRIB2 fixtures of tests/test_scan.c and tests/cli/scan.sh from the
# shipped GFS sample with the eccodes tools. Every field is made constant in space:
#   gh, t  the 1976 U.S. Standard Atmosphere at each pressure level (geopotential m, K),
#   u, v   a 10 m/s wind blowing toward bearing 45*k degrees (k = 0..6), one k per file,
#   w 0, orog 0, sp 101325 Pa; lsm kept as in the sample.
# Valid times: dataDate 2011-10-11 00Z, forecast steps 0, 6, ..., 36 h.
set -e
here=$(cd "$(dirname "$0")" && pwd)
src=${1:-$here/../../../share/balloonmc/weather/gfs.20111008.t00z.2p5deg.f072.grib2}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 - "$tmp" <<'PY'
import math, sys
tmp = sys.argv[1]
# 1976 U.S. Standard Atmosphere below 47 km: (base geopotential height m, base T K, lapse K/m)
layers = [(0.0, 288.15, -0.0065), (11000.0, 216.65, 0.0), (20000.0, 216.65, 0.001),
          (32000.0, 228.65, 0.0028), (47000.0, 270.65, 0.0)]
g0, R = 9.80665, 8.31432 / 0.0289644
def std(p):
    pb = 101325.0
    for i, (hb, tb, lr) in enumerate(layers[:-1]):
        htop = layers[i + 1][0]
        ptop = pb * (tb / (tb + lr * (htop - hb))) ** (g0 / (R * lr)) if lr else pb * math.exp(-g0 * (htop - hb) / (R * tb))
        if p >= ptop:
            if lr:
                h = hb + tb / lr * ((p / pb) ** (-R * lr / g0) - 1.0)
            else:
                h = hb - R * tb / g0 * math.log(p / pb)
            return h, tb + lr * (h - hb)
        pb = ptop
    raise ValueError(p)
levels = [10, 20, 30, 50, 70, 100, 150, 200, 250, 300, 350, 400, 450, 500, 550, 600, 650, 700,
          750, 800, 850, 900, 925, 950, 975, 1000]
for k in range(7):
    b = math.radians(45.0 * k)
    u, v = 10.0 * math.sin(b), 10.0 * math.cos(b)
    with open("%s/rules%d" % (tmp, k), "w") as f:
        f.write('set dataDate = 20111011; set dataTime = 0; set forecastTime = %d;\n' % (6 * k))
        for lev in levels:
            h, t = std(lev * 100.0)
            f.write('if (shortName is "gh" && level == %d) { set scaleValuesBy = 0; set offsetValuesBy = %.3f; }\n' % (lev, h))
            f.write('if (shortName is "t" && level == %d) { set scaleValuesBy = 0; set offsetValuesBy = %.3f; }\n' % (lev, t))
        f.write('if (shortName is "u") { set scaleValuesBy = 0; set offsetValuesBy = %.9f; }\n' % u)
        f.write('if (shortName is "v") { set scaleValuesBy = 0; set offsetValuesBy = %.9f; }\n' % v)
        f.write('if (shortName is "w" || shortName is "orog") { set scaleValuesBy = 0; }\n')
        f.write('if (shortName is "sp") { set scaleValuesBy = 0; set offsetValuesBy = 101325; }\n')
        f.write('write "%s/wind-f%02d.grib2";\n' % (tmp, 6 * k))
PY
for k in 0 1 2 3 4 5 6; do
	grib_filter "$tmp/rules$k" "$src"
done
for f in "$tmp"/wind-f*.grib2; do
	cp "$f" "$here/"
done
