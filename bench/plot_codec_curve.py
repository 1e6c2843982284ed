#!/usr/bin/env python3
"""Draws the clip codec's size/error curve (the CSV of bench/codec_curve.sh)
with gltfpack -cc's sizes for the same inputs as marks, into a PNG.

Usage: bench/plot_codec_curve.py curve.csv gltfpack.csv out.png
gltfpack.csv: input,label,bytes   (one row per gltfpack setting measured)
Needs python3-matplotlib (Debian); only the documentation uses it."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

curve, marks, out = sys.argv[1], sys.argv[2], sys.argv[3]
series = {}
for row in csv.DictReader(open(curve)):
    series.setdefault(row["input"], []).append(
        (float(row["max_error"]), int(row["clip_bytes"])))
gltf = {}
for row in csv.DictReader(open(marks)):
    gltf.setdefault(row["input"], []).append((row["label"], int(row["bytes"])))

fig, ax = plt.subplots(figsize=(9, 6), dpi=110)
colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
for i, (name, pts) in enumerate(series.items()):
    pts.sort()
    c = colors[i % len(colors)]
    ax.plot([p[0] for p in pts], [p[1] / 1024 for p in pts], "o-", color=c, label=name)
    for label, b in gltf.get(name, []):
        ax.axhline(b / 1024, color=c, linestyle=":" if "af 0" in label else "--", linewidth=1)
        ax.annotate("gltfpack " + label, (pts[-1][0], b / 1024), color=c, fontsize=7,
                    ha="right", va="bottom")
ax.axvline(5.6e-5, color="grey", linewidth=0.8)
ax.annotate("default (ACL's 0.01 cm at 1.8 m)", (5.6e-5, ax.get_ylim()[0]), rotation=90,
            fontsize=7, color="grey", va="bottom", ha="right")
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("--max-error (largest virtual-vertex error, fraction of the skeleton's height)")
ax.set_ylabel("CLIP section, KiB (stored)")
ax.set_title("skelconv clip codec: size against error (lines: gltfpack -cc animation bytes)")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out)
