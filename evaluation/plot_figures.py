#!/usr/bin/env python3
"""Figures of `obslam bench` and `obslam demo`, drawn from the CSV files they write.

usage: python3 plot_figures.py DIR

Reads whichever of these DIR holds and writes PNG files into DIR/figures/:
  paper_std.csv, paper_trajectories.csv   the paper's Section-6 figures (Figs. 2-9)
  monte_carlo_over_time.csv, monte_carlo_bounds.csv   NEES and RMSE over time
  large_prior_monte_carlo_*.csv           the same for large initial attitude errors
  real_imu_monte_carlo_*.csv              the same for the real-IMU case with bias states
  timing_vs_map_size.csv                  wall time against the number of landmarks
  smoother_scaling.csv                    benchmarks/smoother_scale --csv: the smoother
                                          against flight length and landmark count
  observability_over_time.csv             obslam observability --over_time: the standard
                                          deviation implied along each direction over time
The CSV files are the record; this script only draws them (matplotlib, no other
dependency), so it can be edited and re-run on them.
"""

import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "covariance_simulation": dict(color="black", linestyle="--", label="covariance simulation (truth, r(t))"),
    "covariance_simulation_pwcs": dict(color="0.55", linestyle=":", label="covariance simulation, r frozen per segment (PWCS)"),
    "ekf": dict(color="tab:red", label="EKF"),
    "fej_ekf": dict(color="tab:blue", label="FEJ-EKF"),
    "invariant_ekf": dict(color="tab:purple", linestyle="-.", label="invariant EKF"),
    "batch": dict(color="tab:green", label="batch smoother (marginals)"),
    "truth": dict(color="black", label="true"),
    "ins": dict(color="tab:orange", linestyle="--", label="INS alone"),
}
RAD2DEG = 180.0 / math.pi


def read(path):
    """Rows of a CSV whose first line is a '#'-prefixed header, as dicts keyed by column name."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        header[0] = header[0].lstrip("#")
        return [dict(zip(header, row)) for row in reader]


def number(text):
    return float(text) if text not in ("", None) else float("nan")


def by_key(rows, key):
    groups = {}
    for row in rows:
        groups.setdefault(row[key], []).append(row)
    return groups


def save(fig, out, name):
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print("wrote " + path)


def std_figure(groups, columns, titles, ylabel, out, name, suptitle, scale=1.0, t_min=None):
    fig, axes = plt.subplots(len(columns), 1, figsize=(8, 2.4 * len(columns) + 0.6), sharex=True)
    axes = axes if len(columns) > 1 else [axes]
    for ax, column, title in zip(axes, columns, titles):
        for name_, rows in groups.items():
            t = [number(r["t [s]"]) for r in rows]
            y = [number(r[column]) * scale for r in rows]
            keep = [(a, b) for a, b in zip(t, y) if not math.isnan(b) and (t_min is None or a >= t_min)]
            if keep:
                ax.plot([a for a, _ in keep], [b for _, b in keep], **STYLE.get(name_, {"label": name_}))
        ax.set_yscale("log")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.grid(True, alpha=0.3, which="both")
    axes[-1].set_xlabel("time [s]")
    axes[0].legend(fontsize=8)
    fig.suptitle(suptitle)
    save(fig, out, name)


def paper_figures(d, out):
    std = os.path.join(d, "paper_std.csv")
    if os.path.exists(std):
        g = by_key(read(std), "estimator")
        xyz = ["x (east)", "y (north)", "z (up)"]
        std_figure(g, ["dp_x [m]", "dp_y [m]", "dp_z [m]"], xyz, "std [m]", out, "fig3_position_std.png",
                   "Fig. 3: position error standard deviation")
        std_figure(g, ["dv_x [m/s]", "dv_y [m/s]", "dv_z [m/s]"], xyz, "std [m/s]", out, "fig4_velocity_std.png",
                   "Fig. 4: velocity error standard deviation")
        std_figure(g, ["roll [rad]", "pitch [rad]", "yaw [rad]"], ["roll", "pitch", "yaw"], "std [deg]", out,
                   "fig5_attitude_std.png", "Fig. 5: attitude error standard deviation", scale=RAD2DEG)
        std_figure(g, ["m1_x [m]", "m1_y [m]", "m1_z [m]"], xyz, "std [m]", out, "fig6_feature1_std.png",
                   "Fig. 6: feature 1 position standard deviation (from 10 s)", t_min=10.0)
        std_figure(g, ["m2_x [m]", "m2_y [m]", "m2_z [m]"], xyz, "std [m]", out, "fig7_feature2_std.png",
                   "Fig. 7: feature 2 position standard deviation")
        std_figure(g, ["m2_minus_p_x [m]", "m2_minus_p_y [m]", "m2_minus_p_z [m]"], xyz, "std [m]", out,
                   "fig8_feature2_relative_std.png", "Fig. 8: feature 2 relative to the vehicle, m2 - p")
        std_figure(g, ["m2_minus_m1_x [m]", "m2_minus_m1_y [m]", "m2_minus_m1_z [m]"], xyz, "std [m]", out,
                   "fig9_baseline_std.png", "Fig. 9: relative position between the features, m2 - m1")
    traj = os.path.join(d, "paper_trajectories.csv")
    if os.path.exists(traj):
        g = by_key(read(traj), "source")
        fig, (top, side) = plt.subplots(1, 2, figsize=(11, 4.2))
        for source, rows in g.items():
            style = STYLE.get(source, {"label": source})
            top.plot([number(r["x [m]"]) for r in rows], [number(r["y [m]"]) for r in rows], **style)
            side.plot([number(r["t [s]"]) for r in rows], [number(r["z [m]"]) for r in rows], **style)
        top.set_xlabel("x (east) [m]")
        top.set_ylabel("y (north) [m]")
        top.set_title("top view", fontsize=10)
        side.set_xlabel("time [s]")
        side.set_ylabel("z (up) [m]")
        side.set_title("altitude", fontsize=10)
        for ax in (top, side):
            ax.grid(True, alpha=0.3)
        top.legend(fontsize=8)
        fig.suptitle("Fig. 2: true, INS-alone and estimated trajectories")
        save(fig, out, "fig2_trajectories.png")


def monte_carlo_figures(d, out, prefix=""):
    path = os.path.join(d, prefix + "monte_carlo_over_time.csv")
    if not os.path.exists(path):
        return
    g = by_key(read(path), "estimator")
    bounds = {}
    bpath = os.path.join(d, prefix + "monte_carlo_bounds.csv")
    if os.path.exists(bpath):
        for row in read(bpath):
            bounds[int(row["dof"])] = (number(row["lower"]), number(row["upper"]), int(row["runs"]))
    panels = [("nees_position", "position (3 dof)", 3), ("nees_velocity", "velocity (3 dof)", 3),
              ("nees_attitude", "attitude (3 dof)", 3), ("nees_yaw", "yaw alone (1 dof)", 1)]
    if any(math.isfinite(number(r.get("nees_bias", "nan"))) for rows in g.values() for r in rows):
        panels.append(("nees_bias", "IMU biases (6 dof)", 6))
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.75 * len(panels)), sharex=True)
    for ax, (column, title, dof) in zip(axes, panels):
        for name, rows in g.items():
            values = [number(r.get(column, "nan")) for r in rows]
            if not any(math.isfinite(v) for v in values):
                continue
            ax.plot([number(r["t [s]"]) for r in rows], values, **STYLE.get(name, {"label": name}))
        if dof in bounds:
            lo, hi, runs = bounds[dof]
            ax.axhline(lo, color="0.4", linewidth=0.8, linestyle="--", label="95%% bounds (%d runs)" % runs)
            ax.axhline(hi, color="0.4", linewidth=0.8, linestyle="--")
        ax.set_yscale("log")
        ax.set_ylabel("average NEES")
        ax.set_title(title, fontsize=10)
        ax.grid(True, alpha=0.3, which="both")
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle("Monte Carlo: average NEES over time" + (" (%s)" % prefix.rstrip("_") if prefix else ""))
    save(fig, out, prefix + "monte_carlo_nees.png")

    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for ax, (column, label) in zip(axes, [("rmse_position [m]", "position [m]"),
                                          ("rmse_velocity [m/s]", "velocity [m/s]"),
                                          ("rmse_attitude [deg]", "attitude [deg]")]):
        for name, rows in g.items():
            ax.plot([number(r["t [s]"]) for r in rows], [number(r[column]) for r in rows],
                    **STYLE.get(name, {"label": name}))
        ax.set_ylabel("RMSE " + label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle("Monte Carlo: RMSE over time" + (" (%s)" % prefix.rstrip("_") if prefix else ""))
    save(fig, out, prefix + "monte_carlo_rmse.png")


def timing_figure(d, out):
    path = os.path.join(d, "timing_vs_map_size.csv")
    if not os.path.exists(path):
        return
    rows = read(path)
    L = [number(r["landmarks"]) for r in rows]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.loglog(L, [number(r["ekf [s]"]) for r in rows], "o-", **STYLE["ekf"])
    ax.loglog(L, [number(r["batch [s]"]) for r in rows], "s-", color="tab:green",
              label="batch smoother (solve + marginal covariances)")
    ax.set_xlabel("landmarks")
    ax.set_ylabel("wall time [s]")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=8)
    ax.set_title("Wall time against map size (same flight)")
    save(fig, out, "timing_vs_map_size.png")


def smoother_scaling_figure(d, out):
    path = os.path.join(d, "smoother_scaling.csv")
    if not os.path.exists(path):
        return
    rows = by_key(read(path), "sweep")
    fig, (by_length, by_landmarks) = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, sweep, x_key, x_label in ((by_length, "length", "length_s", "flight length [s] (landmarks in proportion)"),
                                      (by_landmarks, "landmarks", "landmarks", "landmarks (fixed length)")):
        data = rows.get(sweep, [])
        if not data:
            continue
        x = [number(r[x_key]) for r in data]
        ax.loglog(x, [number(r["solve_s"]) for r in data], "o-", color="tab:green", label="solve")
        ax.loglog(x, [number(r["covariance_s"]) for r in data], "s--", color="tab:olive", label="marginal covariances")
        ax.set_xlabel(x_label)
        ax.set_ylabel("wall time [s]")
        ax.grid(True, alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle("Batch smoother scaling (corridor flight, 10 Hz keyframes)")
    save(fig, out, "smoother_scaling.png")


def observability_over_time_figure(d, out):
    path = os.path.join(d, "observability_over_time.csv")
    if not os.path.exists(path):
        return
    rows = read(path)
    by_direction = by_key(rows, "direction")
    names = list(by_direction)
    cols = 3
    nrows = (len(names) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 2.8 * nrows), squeeze=False)
    style = {"time_varying": dict(color="tab:blue", label="time-varying TOM (true r(t))"),
             "pwcs": dict(color="tab:red", linestyle="--", marker="o", markersize=3,
                          label="PWCS TOM (r frozen per segment)")}
    for ax, name in zip(axes.flat, names):
        groups = by_key(by_direction[name], "analysis")
        for analysis in ("time_varying", "pwcs"):
            data = groups.get(analysis, [])
            if data:
                ax.semilogy([number(r["t [s]"]) for r in data], [number(r["std"]) for r in data], **style[analysis])
        unit = by_direction[name][0]["unit"]
        values = [number(r["std"]) for r in by_direction[name] if number(r["std"]) > 0]
        if values:
            top = max(values)
            ax.set_ylim(min(min(values) * 0.5, top * 1e-2), top * 1.5)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel("std [%s]" % unit if unit != "1" else "std")
        ax.set_xlabel("t [s]")
        ax.grid(True, alpha=0.3, which="both")
    for ax in list(axes.flat)[len(names):]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=7)
    fig.suptitle("Standard deviation implied along each direction by the TOM rows up to t "
                 "(flat: unobservable; falling: a manoeuvre made it observable)", fontsize=9)
    save(fig, out, "observability_over_time.png")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    out = os.path.join(d, "figures")
    os.makedirs(out, exist_ok=True)
    paper_figures(d, out)
    monte_carlo_figures(d, out)
    monte_carlo_figures(d, out, "large_prior_")
    monte_carlo_figures(d, out, "real_imu_")
    timing_figure(d, out)
    smoother_scaling_figure(d, out)
    observability_over_time_figure(d, out)


if __name__ == "__main__":
    main()
