"""The layers' rules (docs/layout.md, "Include rules"), in the sources and in CMake: each
folder may include, and link, only the project folders listed for it, and the
code that runs on the crane's computer no MuJoCo, OpenGL, ffmpeg or Linux CAN.
- Includes: every #include of a file in a layer's folder, a relative one
  ("../controller/x.h", "x.h") resolved the way the compiler does (the
  including file's folder first, then the source root) to the folder it
  really names.
- Links: every target_link_libraries of a target defined in a layer's
  CMakeLists.txt. A project target it links directly must be of an allowed
  folder; MuJoCo, OpenGL and ffmpeg must not be anywhere in what it links,
  directly or through other project targets (crane-deploy likewise).
Fails naming the file, the line and what breaks a rule.
Usage: include_rules.py SOURCE_DIR"""
import os
import pathlib
import re
import sys

# folder -> the project folders it may include and link (itself always).
ALLOWED = {
    "core": set(),
    "kinematics": set(),
    "metrics": set(),  # verdicts and the damping fit: for simulated runs and crane deploy alike
    "controller/io": {"core"},  # the crane interface: what the plant implements, without the controller
    "controller": {"controller/io", "kinematics", "core"},
    "hydraulics": set(),
    "plugins": {"hydraulics", "kinematics", "core"},
    "scenario": {"core"},  # layout-next.md: scenario -> core only (for now the exceptions in KNOWN)
    "sim": {"plugins", "hydraulics", "kinematics", "scenario", "controller/io", "metrics", "core"},
    "studies": {"sim", "plugins", "kinematics", "scenario", "controller", "controller/io", "metrics", "core"},
    "backends/can": {"controller/io", "core"},
    "backends/deploy": {"backends/can", "controller", "controller/io", "kinematics", "scenario", "metrics", "core"},
    "ecu": {"sim", "studies", "backends/can", "backends/deploy", "scenario", "controller", "controller/io", "kinematics",
            "metrics", "core"},
    "renders": {"sim", "studies", "scenario", "controller", "controller/io", "kinematics", "metrics", "core"},
}
# folder -> system headers it must not include (prefixes).
FORBIDDEN = {
    "core": ["mujoco/", "GL/", "linux/can"],
    "kinematics": ["mujoco/", "GL/", "linux/can"],
    "metrics": ["mujoco/", "GL/", "linux/can"],
    "controller": ["mujoco/", "GL/", "linux/can"],
    "controller/io": ["mujoco/", "GL/", "linux/can"],
    "hydraulics": ["mujoco/", "GL/", "linux/can"],
    "scenario": ["mujoco/", "GL/", "linux/can"],
    "backends/can": ["mujoco/", "GL/"],
    "backends/deploy": ["mujoco/", "GL/", "linux/can"],
}
# The libraries behind those headers, as a link item names them (Linux CAN is
# the kernel's: no library; linking crane_can is a folder rule, backends/can).
LIBRARIES = {
    "MuJoCo": re.compile(r"mujoco", re.I),
    "OpenGL": re.compile(r"^(OpenGL::.*|GL|GLU|EGL|glfw.*|.*osmesa.*)$|^-l(GL|GLU|EGL|OSMesa)$", re.I),
    "ffmpeg": re.compile(r"avcodec|avformat|avutil|swscale|swresample|ffmpeg", re.I),
}
NO_LIBS = {d: ["MuJoCo", "OpenGL", "ffmpeg"] for d in FORBIDDEN}
NO_LIBS["backends/can"] = ["MuJoCo", "OpenGL", "ffmpeg"]
# Programs outside the layers with the same duty: the crane computer's (docs/layout.md: no MuJoCo, GL or ffmpeg).
NO_LIBS_TARGETS = {"crane-deploy": ["MuJoCo", "OpenGL", "ffmpeg"]}
# Known violations, each with the issue that removes it. An entry that no
# longer matches anything is itself an error (so the list cannot go stale).
KNOWN = {
    # Issue 21 part 5: the RunSpec is to hold plain controller parameters. Today it holds
    # controller::ControllerConfig itself (with the paper's tables and Deadband), the scenario's
    # path is planned with controller::Trajectory (PathFromMeasured) and the nominal strokes
    # checked there, EstimatorFor loads the controller's estimator: moving them is its own change
    # through sim, studies, deploy and ecu.
    ("scenario", "controller"): "RunSpec holds controller::ControllerConfig; PathFromMeasured, EstimatorFor",
    ("scenario", "kinematics"): "RunSpec's path ends are kinematics::CylinderPositions",
    ("scenario", "metrics"): "RunSpec holds metrics::VerdictCriteria (verdict.band, verdict.window)",
}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
SOURCES = (".h", ".cc", ".c", ".hpp", ".cpp")


def folder_of(path):
    for d in sorted(ALLOWED, key=len, reverse=True):
        if path == d or path.startswith(d + "/"):
            return d
    return None


def resolve(root, f, inc, quote):
    """The project path an include names (None: not a project file)."""
    if quote == '"':
        local = os.path.normpath(os.path.join(os.path.dirname(f.relative_to(root).as_posix()), inc))
        # A path that climbs ("../x/y.h") is the including folder's whether or not the file exists:
        # it can only mean that. Otherwise the includer's folder if it has the file, then the root.
        if ".." in pathlib.PurePosixPath(inc).parts or (root / local).is_file():
            return None if local.startswith("..") else local
    return os.path.normpath(inc)


def check_includes(root, errors, seen_known):
    files = 0
    for d in ALLOWED:
        for f in sorted((root / d).rglob("*")):
            if f.suffix not in SOURCES:
                continue
            rel = f.relative_to(root).as_posix()
            if folder_of(rel) != d:
                continue  # a sub-folder with rules of its own (controller/io)
            files += 1
            for n, line in enumerate(f.read_text(errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                quote, inc = m.group(1), m.group(2)
                for bad in FORBIDDEN.get(d, []):
                    if inc.startswith(bad):
                        errors.append(f"{rel}:{n}: {d}/ must not include <{inc}>")
                path = resolve(root, f, inc, quote)
                if path is None:
                    if inc.startswith(".."):
                        errors.append(f"{rel}:{n}: \"{inc}\" climbs out of the source tree")
                    continue
                target = folder_of(path)
                if target is None or target == d:
                    continue
                shown = inc if inc == path else f"{inc}, that is {path}"
                if target not in ALLOWED[d]:
                    if (d, target) in KNOWN:
                        seen_known.add((d, target))
                        continue
                    errors.append(f"{rel}:{n}: {d}/ may not include {target}/ (\"{shown}\"); allowed: "
                                  f"{', '.join(sorted(ALLOWED[d])) or 'nothing'}")
    return files


# ---- CMake ---------------------------------------------------------------------
COMMAND = re.compile(r"\b(add_library|add_executable|target_link_libraries)\s*\(", re.I)
KEYWORDS = {"PUBLIC", "PRIVATE", "INTERFACE", "LINK_PUBLIC", "LINK_PRIVATE", "LINK_INTERFACE_LIBRARIES", "STATIC",
            "SHARED", "MODULE", "OBJECT", "UNKNOWN", "IMPORTED", "GLOBAL", "EXCLUDE_FROM_ALL", "WIN32", "MACOSX_BUNDLE",
            "debug", "optimized", "general"}


def commands(text):
    """(name, line, [arguments]) of the commands above: comments dropped, a quoted argument one argument."""
    # Comments out (a '#' inside quotes is text), keeping the line count.
    text = re.sub(r'"(?:\\.|[^"\\])*"|#[^\n]*', lambda m: m.group(0) if m.group(0)[0] == '"' else "", text)
    for m in COMMAND.finditer(text):
        args, depth = [], 1
        for tok in re.finditer(r'"(?:\\.|[^"\\])*"|[()]|[^\s()"]+', text[m.end():]):
            t = tok.group(0)
            depth += {"(": 1, ")": -1}.get(t, 0)
            if depth == 0:
                break
            if t not in "()":
                args.append(t[1:-1] if t[0] == '"' else t)
        yield m.group(1).lower(), text.count("\n", 0, m.start()) + 1, args


def unwrap(item):
    """A link item without its generator expressions ($<BUILD_INTERFACE:x> is x); '' for a condition's empty side."""
    while True:
        m = re.fullmatch(r"\$<[A-Za-z_]+(?:,[^:>]*)?:(.*)>", item)
        if not m:
            return item
        item = m.group(1)


def read_cmake(root):
    """Project targets: name -> {folder, file, links: [(item, line)]}; aliases resolved."""
    targets, aliases, links = {}, {}, []
    lists = [root / "CMakeLists.txt"] + sorted(p for d in ALLOWED for p in (root / d).rglob("CMakeLists.txt"))
    lists += sorted((root / "apps").glob("CMakeLists.txt"))
    for cm in dict.fromkeys(lists):
        if not cm.is_file():
            continue
        here = cm.parent.relative_to(root).as_posix()
        here = "" if here == "." else here
        for name, line, args in commands(cm.read_text(errors="replace")):
            rel = f"{cm.relative_to(root).as_posix()}:{line}"
            if name in ("add_library", "add_executable") and args:
                if len(args) >= 3 and args[1] == "ALIAS":
                    aliases[args[0]] = args[2]
                    continue
                folders = {folder_of(os.path.normpath(os.path.join(here, s))) for s in args[1:]
                           if s not in KEYWORDS and "$" not in s and not os.path.isabs(s)}
                folders.discard(None)
                folder = folders.pop() if len(folders) == 1 else folder_of(here) if here else None
                targets[args[0]] = {"folder": folder, "file": rel, "links": []}
            elif name == "target_link_libraries" and args:
                links.append((args[0], rel, args[1:]))
    for target, rel, items in links:
        t = targets.get(aliases.get(target, target))
        if t is None:
            continue  # a target defined outside the files read (tests, fuzz, ...): no rules
        for item in items:
            item = unwrap(item)
            if item and item not in KEYWORDS:
                t["links"].append((aliases.get(item, item), rel))
    return targets


def check_links(root, errors):
    targets = read_cmake(root)

    def closure(name, chain, out):
        for item, _ in targets[name]["links"]:
            if item in out:
                continue
            out[item] = chain + [item]
            if item in targets:
                closure(item, chain + [item], out)
        return out

    checked = 0
    for name, t in sorted(targets.items()):
        d = t["folder"]
        banned = NO_LIBS.get(d, []) + NO_LIBS_TARGETS.get(name, [])
        if d not in ALLOWED and not banned:
            continue
        checked += 1
        for item, rel in t["links"]:
            if "${" in item:
                errors.append(f"{rel}: {name} links {item}: name the targets, a variable hides them from the link rules")
            elif item in targets and d in ALLOWED:
                g = targets[item]["folder"]
                if g is not None and g != d and g not in ALLOWED[d] and (d, g) not in KNOWN:
                    errors.append(f"{rel}: {name} ({d}/) may not link {item} ({g}/); allowed: "
                                  f"{', '.join(sorted(ALLOWED[d])) or 'nothing'}")
            elif item not in targets and item.startswith("crane"):
                errors.append(f"{rel}: {name} links {item}, which no CMakeLists.txt read here defines")
        for item, chain in closure(name, [name], {}).items():
            for lib in banned:
                if item not in targets and LIBRARIES[lib].search(item):
                    how = " -> ".join(chain)
                    errors.append(f"{t['file']}: {name} ({d or 'the crane computer'}) must not link {lib}: {how}")
    return checked, len(targets)


def main():
    root = pathlib.Path(sys.argv[1])
    errors, seen_known = [], set()
    files = check_includes(root, errors, seen_known)
    for k, why in KNOWN.items():
        if k in seen_known:
            print(f"known: {k[0]}/ includes {k[1]}/: {why}")
        else:
            errors.append(f"the known violation {k[0]}/ -> {k[1]}/ is gone: remove it from KNOWN")
    checked, defined = check_links(root, errors)
    if defined == 0 or checked == 0:
        errors.append(f"no CMake targets found under {root}: the link rules checked nothing")
    for e in errors:
        print("FAIL:", e)
    print(f"{files} files checked against the include rules, {checked} of {defined} CMake targets against the link rules")
    print(f"{1 if not errors else 0} passed, {1 if errors else 0} failed")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
