"""Timings and accuracy of ``ringdyn section`` (prints, never asserts).

Run: ``python benchmarks/bench_section.py``. Target (issue 11): ``ringdyn section`` <= 2 s
wall, start to exit, for the built-in case. Prints the whole command (a subprocess, best
of 3, so Python start-up and imports count), the in-process command, and the 2-D FE
solve alone for the sections of docs/sections.md, with the torsion bracket per mesh.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

SECTIONS = {
    "rectangle": "",
    "keystone 4 deg": '[ring.section]\nshape = "keystone"\ntaper_deg = 4.0\n',
    "inner bevel 0.5 mm": '[ring.section]\nshape = "inner-bevel"\nbevel_m = 0.5e-3\n'
                          'corner = "top"\n',
    "inner step 1 x 0.4 mm": '[ring.section]\nshape = "inner-step"\nstep_radial_m = 1e-3\n'
                             'step_axial_m = 0.4e-3\ncorner = "top"\n',
}


def best_wall(argv: list[str], repeat: int = 3) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True)
        best = min(best, time.perf_counter() - t)
    return best


def main() -> None:
    import tomllib

    from analytic.section import section_outline
    from fem.section_fe import solve_section
    from validation.case import parse_case
    from validation.section import section_command

    exe = [sys.executable, "-m", "validation", "section", "--quiet"]
    print(f"ringdyn section (built-in case, whole command): {best_wall(exe):.2f} s "
          "(target <= 2 s)")
    with tempfile.TemporaryDirectory() as tmp:
        for name, text in SECTIONS.items():
            path = Path(tmp) / "c.toml"
            path.write_text(text)
            wall = best_wall([*exe, "--case", str(path), "--out", tmp])
            case = parse_case(tomllib.loads(text))
            t = time.perf_counter()
            doc = section_command(case)
            inproc = time.perf_counter() - t
            print(f"  {name:24s} command with --out {wall:5.2f} s; in-process "
                  f"{inproc:5.2f} s; J = {doc['torsion_constant_m4']:.6e} m^4, bracket "
                  f"{doc['torsion_bracket_rel']:.1e}, {doc['fe']['n_elements']} elements")
            outline = section_outline(case.section, case.ring.radial_thickness_m,
                                      case.ring.axial_width_m)
            for frac in (1 / 4, 1 / 8, 1 / 16):
                t = time.perf_counter()
                res = solve_section(outline, h_m=frac * case.ring.axial_width_m)
                print(f"      h = b/{round(1 / frac):2d}: {time.perf_counter() - t:5.2f} s, "
                      f"{res.provenance['n_elements']:6d} elements, J = "
                      f"{res.torsion_constant_m4:.8e}, bracket {res.torsion_bracket_rel:.2e}, "
                      f"shear centre ({res.shear_centre_r_m * 1e3:.5f}, "
                      f"{res.shear_centre_z_m * 1e3:.5f}) mm")


if __name__ == "__main__":
    main()
