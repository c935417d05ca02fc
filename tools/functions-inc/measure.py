#!/usr/bin/env python3
"""Measures functions.inc internals: writes a scene that #debugs each
function at fixed points, renders it at 1x1 with POV-Ray and with strahl,
and prints the values side by side (worst relative error last).

    tools/functions-inc/measure.py [NAME_SUBSTRING...]

Needs `povray` on PATH and target/release/strahl. The parameter sets are
the ones scenes/incdemo/i_internal.pov uses, plus a second set per function.

    tools/functions-inc/measure.py --rust OUT.rs NAME...

writes POV-Ray's values for the named functions as the table of
crates/scene/tests/functions_inc.rs.
"""
import os, re, subprocess, sys, tempfile

POINTS = [(0.3, 0.7, -0.2), (-1.1, 0.4, 0.9), (0.05, -0.6, 0.35),
          (1.3, 1.2, -0.8), (-0.45, -0.25, -1.4), (0.8, 0.0, 0.6)]

# name: list of parameter lists (after x, y, z)
CASES = {
    "f_algbr_cyl1": [[1, 1.5, 0, 0, 0], [0.7, 3, 1, 0.3, 20]],
    "f_algbr_cyl2": [[-0.3, 5, 0, 0, 0], [0.3, 5, 1, 0.2, 30]],
    "f_algbr_cyl3": [[-1, 3, 0, 0, 0], [-1, 3, 1, 0.1, 10]],
    "f_algbr_cyl4": [[-0.4, 5, 0, 0, 0], [-0.4, 5, 1, 0.5, 45]],
    "f_bicorn": [[-0.01, 3], [1, 1.5]],
    "f_bifolia": [[-1, 3], [0.5, 1]],
    "f_blob": [[1.4, 1, 0.8, 1.2, 1], [0.5, 2, 1.5, 0.5, 2]],
    "f_blob2": [[1, 5, 2, 1], [0.5, 1, 1, 0]],
    "f_boy_surface": [[-0.001, 0.01], [1, 1]],
    "f_comma": [[1], [0.5]],
    "f_cross_ellipsoids": [[0.05, 8, 8, 1], [2, 1, 3, 0]],
    "f_crossed_trough": [[-0.05], [1]],
    "f_cubic_saddle": [[-0.5], [1]],
    "f_cushion": [[-0.25], [1]],
    "f_devils_curve": [[-0.2], [1]],
    "f_devils_curve_2d": [[-1, 0.25, 0.3, 0, 0, 0], [-1, 0.25, 0.3, 1, 0.2, 30]],
    "f_dupin_cyclid": [[-0.05, 0.27, 0.04, 0.55, 0.0, 1.0], [1, 1, 0.3, 0.2, 0.1, 0.8]],
    "f_ellipsoid": [[1 / 0.95, 1 / 0.3, 1 / 0.95]],
    "f_enneper": [[-0.1], [1]],
    "f_flange_cover": [[0.01, 35, 1.5, 1.2], [0.5, 2, 1, 0]],
    "f_folium_surface": [[-0.02, 15, 15], [1, 2, 3]],
    "f_folium_surface_2d": [[-0.01, 12, 20, 0, 0, 0], [-0.01, 12, 20, 1, 0.3, 20]],
    "f_glob": [[-1], [0.5]],
    "f_heart": [[-0.001]],
    "f_helical_torus": [[2, 7, 1, 0.1, 1, 0.5, 1, 6, 2.0, 0], [1, 3, 0.5, 0.2, 0, 0.3, 0.5, 2, 1, 0.3]],
    "f_helix1": [[1, 8, 0.3, 0.9, 0.6, 0.2, 0], [2, 3, 0.2, 1, 1, 1, 30], [3, 2, 0.25, 0.7, 1.5, 2.5, 10]],
    "f_helix2": [[0, 8, 0.35, 0.4, 0, 0.5, 0], [0, 3, 0.6, 0.3, 0, 1.5, 20]],
    "f_hex_x": [[1]],
    "f_hex_y": [[1]],
    "f_hetero_mf": [[1.1, 2.05, 15, 0.26, 0.01, 1], [0.5, 2, 4.5, 0.5, 0.7, 2], [1, 2, 6, 1, 0, 0]],
    "f_hunt_surface": [[-0.01], [1]],
    "f_hyperbolic_torus": [[-0.005, 1, 0.6], [1, 0.5, 0.3]],
    "f_isect_ellipsoids": [[5, 1, 18, 1], [2, 1, 3, 0]],
    "f_kampyle_of_eudoxus": [[-0.001, 0.01, 2], [1, 0.5, 1]],
    "f_kampyle_of_eudoxus_2d": [[-0.001, 0, 2, 0, 0, 0], [-0.001, 0, 2, 1, 0, 90], [1, 0.3, 1, 1, 0.2, 30]],
    "f_klein_bottle": [[-0.0005], [1]],
    "f_kummer_surface_v1": [[-0.01], [1]],
    "f_kummer_surface_v2": [[-0.0005, -0.3, -0.97, 0], [1, 0.5, 0.2, 0.3]],
    "f_lemniscate_of_gerono": [[-0.1], [1]],
    "f_lemniscate_of_gerono_2d": [[-0.1, 1, 1, 0, 2, -45], [-0.1, 1, 1, 1, 2, -45], [1, 0.5, 2, 0, 0, 0]],
    "f_mesh1": [[1 / 8, 1 / 8, 1 / 10, 0.01, 1 / 10], [0.5, 0.3, 0.2, 0.1, 0.3]],
    "f_mitre": [[-0.5], [1]],
    "f_nodal_cubic": [[-0.005], [1]],
    "f_noise_generator": [[1], [2], [3]],
    "f_odd": [[-0.1], [1]],
    "f_ovals_of_cassini": [[-0.1, 0.4, 0.18, 6], [1, 1, 0.5, 2]],
    "f_parabolic_torus": [[-0.1, 0.4, 0.5], [1, 1, 0.3]],
    "f_pillow": [[1], [0.5]],
    "f_piriform": [[0.7], [1]],
    "f_piriform_2d": [[-1, 1, -1, 0.9, 0, 0, 0], [-1, 1, -1, 0.9, 1, 0, -90], [1, 0.5, 2, 0.3, 1, 0.2, 30]],
    "f_poly4": [[0, 1, -1, 0, 0], [0.5, 0.2, 1, -0.3, 0.1]],
    "f_polytubes": [[8, -1, -1 / 100, -0.02, 0.1, -0.25], [3, 0.5, 0.2, 0.1, 0.3, 0.1]],
    "f_quantum": [[0], [1]],
    "f_quartic_cylinder": [[-1, 0.8, 0.2], [1, 0.5, 0.3]],
    "f_quartic_paraboloid": [[-0.01], [1]],
    "f_quartic_saddle": [[0.05], [1]],
    "f_ridge": [[1, 3, 1, 0.2, 0, 0], [0.5, 2, 4, 1, 0.5, 2]],
    "f_ridged_mf": [[2, 3, 1, 0.1, 1, 0], [0.5, 2, 6, 1, 2, 2], [1, 2.2, 3.5, 0.9, 1.5, 1]],
    "f_rounded_box": [[0.3, 1, 1, 1]],
    "f_spikes": [[0.04, 5.6, -4, 0.1, 1], [0.5, 2, 1, 0.3, 0]],
    "f_spikes_2d": [[0.7, 15, 15, 2.2], [0.3, 2, 3, 1]],
    "f_spiral": [[0.2, 0.04, 1, 0, 0, 1], [0.5, 0.1, 2, 0.3, 20, 0.5], [0.3, 0.05, 0.5, 0, 0, 2.5]],
    "f_steiners_roman": [[-1], [0.5]],
    "f_strophoid": [[-0.2, 2, 0.5, 0.9], [1, 1, 0.3, 0.5]],
    "f_strophoid_2d": [[0.02, -8, 0.8, 0.3, 0, 0, 0], [0.02, -8, 0.8, 0.3, 1, 0, 0], [1, 1, 0.5, 0.2, 1, 0.3, 30]],
    "f_superellipsoid": [[0.3, 0.5], [1, 1], [2, 0.2]],
    "f_torus_gumdrop": [[-0.01], [1]],
    "f_umbrella": [[-0.2], [1]],
    "f_torus": [[0.8, 0.2], [1, 0.4]],
    "f_sphere": [[1], [0.4]],
    "f_torus2": [[-1, 0.4, 0.07], [2, 1, 0.3]],
    "f_paraboloid": [[-1], [0.5]],
    "f_ph": [[]],
    "f_r": [[]],
    "f_th": [[]],
    "f_noise3d": [[]],
    "f_witch_of_agnesi": [[-0.09, 0.02], [1, 0.5]],
    "f_witch_of_agnesi_2d": [[-0.2, 0.2, 0.08, 0, 0, 0], [-0.2, 0.2, 0.08, 1, 0, 0], [1, 0.5, 0.3, 1, 0.2, 30]],
}


# POV-Ray computes the multifractals' octave weights on the first call and
# keeps them for later calls with other parameters, so each of their
# cases is measured in a render of its own.
SEPARATE = {"f_hetero_mf", "f_ridge", "f_ridged_mf"}


def scene(names, only_case=None):
    lines = ['#include "functions.inc"']
    for name in names:
        for ci, params in enumerate(CASES[name]):
            if only_case is not None and ci != only_case:
                continue
            for pi, p in enumerate(POINTS):
                args = ", ".join(repr(float(v)) for v in (*p, *params))
                lines.append(f'#debug concat("{name} {ci} {pi} ", str({name}({args}), 0, 12), "\\n")')
    return "\n".join(lines) + "\n"


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    out = {}
    for line in (r.stdout + r.stderr).splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[0].startswith("f_"):
            try:
                out[tuple(parts[:3])] = float(parts[3])
            except ValueError:
                pass
    return out


def internal_ids():
    text = open("/usr/share/povray-3.7/include/functions.inc").read()
    return {m[0]: int(m[1]) for m in re.findall(r"#declare (f_\w+) = function \{ internal\((\d+)\) \}", text)}


def main():
    want = sys.argv[1:]
    rust = None
    if want[:1] == ["--rust"]:
        rust, want = want[1], want[2:]
    if rust:
        names = [n for n in CASES if n in want]
    else:
        names = [n for n in CASES if not want or any(w in n for w in want)]
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    runs = [([n for n in names if n not in SEPARATE], None)]
    runs += [([n], ci) for n in names if n in SEPARATE for ci in range(len(CASES[n]))]
    ref, got = {}, {}
    with tempfile.TemporaryDirectory() as d:
        for run_names, case in runs:
            pov = os.path.join(d, "m.pov")
            with open(pov, "w") as f:
                f.write(scene(run_names, case))
            inc = "+L/usr/share/povray-3.7/include"
            ref.update(run(["povray", "+I" + pov, "+W1", "+H1", "-D", "-V", inc,
                            "-O" + os.path.join(d, "p.png")]))
            got.update(run([os.path.join(root, "target/release/strahl"), pov, "+W1", "+H1",
                            "-D", inc, "-O" + os.path.join(d, "s.png")]))
    if rust:
        ids = internal_ids()
        with open(rust, "w") as f:
            f.write("// Generated by tools/functions-inc/measure.py --rust from POV-Ray 3.7's\n")
            f.write("// #debug output: (internal number, x, y, z and parameters, value).\n")
            f.write("pub const MEASURED: &[(u16, &[f64], f64)] = &[\n")
            for (name, ci, pi), v in sorted(ref.items()):
                args = (*POINTS[int(pi)], *CASES[name][int(ci)])
                f.write(f"    ({ids[name]}, &[{', '.join(repr(float(a)) for a in args)}], {v!r}),\n")
            f.write("];\n")
        return
    worst = {}
    for k, v in sorted(ref.items()):
        g = got.get(k, float("nan"))
        err = abs(g - v) / max(1.0, abs(v))
        if not err <= 1e-6:
            print(f"{' '.join(k):34} povray {v:.12g}  strahl {g:.12g}")
        worst[k[0]] = max(worst.get(k[0], 0.0), err if err == err else 1e9)
    for n in names:
        print(f"{n:28} worst relative error {worst.get(n, float('nan')):.3g}")


if __name__ == "__main__":
    main()
