#!/usr/bin/env python3
"""The report's figures, drawn with matplotlib from the CSV files eco-report writes.

  plots.py profiles PROFILES.csv OUT.png
      Figure 3 of the paper: t-SNE of the scenarios' context vectors to two dimensions, coloured
      by the emission benefit versus IDM; nominal above, MRTL below; columns (a) 20 % penetration,
      (b) protected and (c) unprotected left turns.
  plots.py noise OUT.png SWEEP.csv LABEL [SWEEP.csv LABEL ...]
      Figure 4: CO2 per vehicle against the impairment level, per method, with IDM on the same
      scenarios for reference; one panel per sweep file.

Deterministic: t-SNE has a fixed random_state and PCA initialisation, so the same CSV gives the
same picture.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import TwoSlopeNorm  # noqa: E402
from sklearn.manifold import TSNE  # noqa: E402

CONTEXT = ["lane_length_m", "inflow_veh_h", "speed_limit_m_s", "lanes", "green_s", "red_s"]
LEFT_TURNS = ["none", "protected", "unprotected"]
METHODS = [("nominal", "nominal"), ("mrtl", "MRTL")]
PANELS = [
    ("(a) 20 % penetration", lambda r: abs(float(r["penetration"]) - 0.2) < 1e-9),
    ("(b) protected left turns", lambda r: r["left_turn"] == "protected"),
    ("(c) unprotected left turns", lambda r: r["left_turn"] == "unprotected"),
]


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def features(row):
    x = [float(row[c]) for c in CONTEXT]
    x += [1.0 if row["left_turn"] == t else 0.0 for t in LEFT_TURNS]
    x.append(float(row["penetration"]))
    return x


def embed(scenarios):
    """2-D t-SNE of the standardised context vectors, one point per scenario."""
    x = np.array([features(r) for r in scenarios], dtype=float)
    n = len(x)
    if n < 4:  # too few points for t-SNE: a line keeps the figure honest
        return np.column_stack([np.arange(n, dtype=float), np.zeros(n)])
    std = x.std(axis=0)
    x = (x - x.mean(axis=0)) / np.where(std > 0, std, 1.0)
    perplexity = float(min(30.0, (n - 1) / 3.0))
    return TSNE(n_components=2, perplexity=perplexity, init="pca", random_state=0).fit_transform(x)


def profiles(src, out):
    rows = read_rows(src)
    fig, axes = plt.subplots(2, 3, figsize=(15, 9), squeeze=False)
    for col, (title, keep) in enumerate(PANELS):
        chosen = [r for r in rows if keep(r)]
        by_id = {}
        for r in chosen:
            by_id.setdefault(r["scenario_id"], r)
        ids = sorted(by_id)
        xy = dict(zip(ids, embed([by_id[i] for i in ids]))) if ids else {}
        values = [float(r["co2_benefit_pct"]) for r in chosen]
        limit = float(np.percentile(np.abs(values), 95)) if values else 1.0
        norm = TwoSlopeNorm(vmin=-max(limit, 1e-6), vcenter=0.0, vmax=max(limit, 1e-6))
        for row, (method, label) in enumerate(METHODS):
            ax = axes[row][col]
            mine = [r for r in chosen if r["method"] == method]
            ax.set_title(f"{title}: {label}")
            ax.set_xlabel("latent dimension 1")
            ax.set_ylabel("latent dimension 2")
            if not mine:
                ax.text(0.5, 0.5, f"{label}: not evaluated", ha="center", va="center",
                        transform=ax.transAxes)
                continue
            pts = np.array([xy[r["scenario_id"]] for r in mine])
            benefit = np.array([float(r["co2_benefit_pct"]) for r in mine])
            sc = ax.scatter(pts[:, 0], pts[:, 1], c=benefit, cmap="RdBu", norm=norm, s=14)
            fig.colorbar(sc, ax=ax, label="emission benefit vs IDM (%)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def noise(out, pairs):
    fig, axes = plt.subplots(1, len(pairs), figsize=(6 * len(pairs), 4.5), squeeze=False)
    for ax, (src, label) in zip(axes[0], pairs):
        rows = read_rows(src)
        ax.set_xlabel(label)
        ax.set_ylabel("CO2 (g per vehicle)")
        if not rows:
            ax.text(0.5, 0.5, "no sweep results", ha="center", va="center", transform=ax.transAxes)
            continue
        idm = {}
        for method in sorted({r["method"] for r in rows}):
            mine = sorted((float(r["level"]), float(r["co2_g_per_veh"]),
                           float(r["idm_co2_g_per_veh"])) for r in rows if r["method"] == method)
            ax.plot([m[0] for m in mine], [m[1] for m in mine], marker="o",
                    label=dict(METHODS).get(method, method))
            for level, _, ref in mine:
                idm.setdefault(level, ref)
        levels = sorted(idm)
        ax.plot(levels, [idm[x] for x in levels], linestyle="--", color="grey",
                label="IDM (same scenarios)")
        ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main(argv):
    if len(argv) == 4 and argv[1] == "profiles":
        profiles(argv[2], argv[3])
    elif len(argv) >= 5 and argv[1] == "noise" and len(argv) % 2 == 1:
        noise(argv[2], list(zip(argv[3::2], argv[4::2])))
    else:
        sys.stderr.write(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
