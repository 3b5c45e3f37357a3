"""A lab CSV with an assumed scatter: every row gets sigma1_sd_MPa = PERCENT % of its strength (of
sigma_t for a tension row). A sensitivity study of a diagnosis's noise, never data: the provenance
says so.
    python3 scripts/lab_with_sd.py IN.csv PERCENT OUT.csv"""
import sys

src, percent, dst = sys.argv[1], float(sys.argv[2]), sys.argv[3]
lines = open(src).read().splitlines()
comments = [l for l in lines if l.startswith("#")]
header, *rows = [l for l in lines if not l.startswith("#")]
if "sigma1_sd_MPa" in header.split(","):
    sys.exit(f"{src}: already gives sigma1_sd_MPa")
out = [f"# {src} with an ASSUMED lab scatter: sigma1_sd_MPa = {percent:g} % of each row's strength",
       "# (of sigma_t for the tension row). Not a measurement: a sensitivity study of the DEM diagnosis's noise",
       "# (reports/dem_diagnosis/README.md), which otherwise takes each row as one 10 x 25 mm virtual specimen's draw."]
out += comments + [header + ",sigma1_sd_MPa"]
col = {name: k for k, name in enumerate(header.split(","))}
for r in rows:
    f = r.split(",")
    tension = float(f[col["sigma1_MPa"]]) == 0 and float(f[col["sigma3_MPa"]]) < 0
    strength = -float(f[col["sigma3_MPa"]]) if tension else float(f[col["sigma1_MPa"]])
    out.append(r + ",%.4g" % (percent / 100 * strength))
open(dst, "w").write("\n".join(out) + "\n")
