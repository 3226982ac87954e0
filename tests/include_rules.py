"""The layers' include rules (README.md, "Layout"): each folder may include
only the project folders listed for it, and the code that runs on the crane's
computer no MuJoCo, OpenGL or Linux CAN headers. Fails naming the file, the
line and the include that breaks a rule.
Usage: include_rules.py SOURCE_DIR"""
import pathlib
import re
import sys

# folder -> the project folders it may include (itself always).
ALLOWED = {
    "core": set(),
    "kinematics": set(),
    "controller/io": {"core"},  # the crane interface: what the plant implements, without the controller
    "controller": {"controller/io", "kinematics", "core"},
    "hydraulics": set(),
    "plugins": {"hydraulics", "kinematics", "core"},
    "scenario": {"controller", "controller/io", "kinematics", "core"},
    "sim": {"plugins", "hydraulics", "kinematics", "scenario", "controller/io", "core"},
    "studies": {"sim", "plugins", "kinematics", "scenario", "controller", "controller/io", "core"},
    "backends/can": {"controller/io", "core"},
    "backends/deploy": {"backends/can", "controller", "controller/io", "kinematics", "scenario", "core"},
    "ecu": {"sim", "studies", "backends/can", "backends/deploy", "scenario", "controller", "controller/io", "kinematics",
            "core"},
    "renders": {"sim", "studies", "scenario", "controller", "controller/io", "kinematics", "core"},
}
# folder -> system headers it must not include (prefixes).
FORBIDDEN = {
    "core": ["mujoco/", "GL/", "linux/can"],
    "kinematics": ["mujoco/", "GL/", "linux/can"],
    "controller": ["mujoco/", "GL/", "linux/can"],
    "controller/io": ["mujoco/", "GL/", "linux/can"],
    "hydraulics": ["mujoco/", "GL/", "linux/can"],
    "scenario": ["mujoco/", "GL/", "linux/can"],
    "backends/can": ["mujoco/", "GL/"],
    "backends/deploy": ["mujoco/", "GL/", "linux/can"],
}
# Known violations, each with the issue that removes it. An entry that no
# longer matches anything is itself an error (so the list cannot go stale).
KNOWN = {}
PROJECT = ["backends/can", "backends/deploy", "controller/io"] + [d for d in ALLOWED if "/" not in d] + ["apps", "tests", "bench", "fuzz", "examples"]
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def folder_of(path):
    for d in sorted(ALLOWED, key=len, reverse=True):
        if path == d or path.startswith(d + "/"):
            return d
    return None


def main():
    root = pathlib.Path(sys.argv[1])
    errors, seen_known, files = [], set(), 0
    for d in ALLOWED:
        for f in sorted((root / d).rglob("*")):
            if f.suffix not in (".h", ".cc", ".c", ".hpp", ".cpp"):
                continue
            rel = f.relative_to(root).as_posix()
            if folder_of(rel) != d:
                continue  # a sub-folder with rules of its own (controller/io)
            files += 1
            for n, line in enumerate(f.read_text(errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                inc = m.group(2)
                for bad in FORBIDDEN.get(d, []):
                    if inc.startswith(bad):
                        errors.append(f"{rel}:{n}: {d}/ must not include <{inc}>")
                target = folder_of(inc)
                if target is None or target == d:
                    continue
                if target not in ALLOWED[d]:
                    if (d, target) in KNOWN:
                        seen_known.add((d, target))
                        continue
                    errors.append(f"{rel}:{n}: {d}/ may not include {target}/ (\"{inc}\"); allowed: "
                                  f"{', '.join(sorted(ALLOWED[d])) or 'nothing'}")
    for k, why in KNOWN.items():
        if k in seen_known:
            print(f"known: {k[0]}/ includes {k[1]}/: {why}")
        else:
            errors.append(f"the known violation {k[0]}/ -> {k[1]}/ is gone: remove it from KNOWN")
    for e in errors:
        print("FAIL:", e)
    print(f"{files} files checked against the include rules")
    print(f"{1 if not errors else 0} passed, {1 if errors else 0} failed")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
