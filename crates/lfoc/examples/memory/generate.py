#!/usr/bin/env python3
"""Generated task programs for the memory figures of BENCHMARKS.md ("Memory per input byte").

    generate.py check BYTES    check_bench's program (crates/lfoc/examples/check_bench.rs),
                               grown to at least BYTES bytes
    generate.py compile CYCLES bench_compile's program (crates/lfoc/examples/bench_compile.rs),
                               CYCLES grasp/ptg11/stg12/ptg13/release cycles shuttling a box

Deterministic: the same arguments give the same bytes.
"""
import sys


def check_program(size):
    out = ["scene {\n  table = surface plane +z 0 m;\n"]
    for i in range(8):
        out.append(f"  box{i} = object box(6 cm, 4 cm, 10 cm) at ({0.1 * i:.2f}, -0.3, 0.05) on table;\n")
    out.append("  plate = object cylinder(r 8 cm, h 1.5 cm) at (0.3, 0.3, 0.0075) on table;\n")
    out.append("  drawer = drawer box(14 cm, 30 cm, 8 cm) at (1.2, 0, 0.04) rails -x travel 10 cm handle (1.1, 0, 0.05);\n")
    out.append("  door = door box(2 cm, 20 cm, 25 cm) at (1.5, 0, 0.125) hinge -z at (1.5, 0.1, 0.125) range 0 deg to 90 deg handle (1.485, -0.08, 0.15);\n}\nhand right shadow_lite;\n")
    n = sum(len(s) for s in out)
    cycle = 0
    while n < size:
        k = cycle % 10
        if k == 8:
            t = "grasp drawer lazy approach +x;\nptg3 -x 5 cm;\nptg3 +x 5 cm;\nrelease depart -x;\n"
        elif k == 9:
            t = "grasp door active approach +x;\nptg5 about -z at (1.5, 0.1, 0.125) by 30 deg;\nptg5 about +z at (1.5, 0.1, 0.125) by 30 deg;\nrelease depart -x;\n"
        else:
            x = f"{0.1 * k:.2f}"
            t = f"grasp box{k} passive approach -z;\nptg11 up 10 cm;\nstg12 via [({x}, 0, 0.2), ({x}, -0.3, 0.15)];\nptg13 onto table;\nrelease depart +z;\n"
        out.append(t)
        n += len(t)
        cycle += 1
    return "".join(out)


def compile_program(cycles):
    out = ["scene {\n  table = surface plane +z 0 m;\n  box = object box(6 cm, 4 cm, 10 cm) at (0, -0.1, 0.05) on table upright +z;\n}\n\nhand right shadow_lite;\n\n"]
    for c in range(cycles):
        to = "(0.05, 0.1, 0.13)" if c % 2 == 0 else "(0, -0.1, 0.13)"
        out.append(f"grasp box passive approach -z;\nptg11 up 10 cm;\nstg12 via [(0.02, -0.02, 0.16), {to}];\nptg13 onto table surface +z;\nrelease depart +z;\n")
    return "".join(out)


if __name__ == "__main__":
    kind, n = sys.argv[1], int(sys.argv[2])
    sys.stdout.write(check_program(n) if kind == "check" else compile_program(n))
