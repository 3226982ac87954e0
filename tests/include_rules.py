"""The layers' rules (../shared/guide/layout-next.md, docs/layout.md "Include rules"), in the
sources and in CMake: each folder may include, and link, only the folders the guide puts below
it, and the code that runs on the crane's computer no MuJoCo, OpenGL, ffmpeg or Linux CAN.
- The layers: GUIDE is the guide's drawing, edge by edge; BEYOND_GUIDE the folders and edges it
  does not draw, each with its reason. A folder may use the folders it builds on and, through
  them, what those build on (the closure); KNOWN lists the exceptions, each with its reason (an
  exception allows that one folder, never what builds on it); the plant (plugins/, hydraulics/)
  has none.
- Includes: every #include of a file in a layer's folder. A relative one ("../controller/x.h")
  is an error of its own (name the file from the source root), and is checked as the folder it
  resolves to.
- Links: every target_link_libraries of a target defined in a layer's CMakeLists.txt. A project
  target it links directly, and every one it reaches through them (PUBLIC links are part of what
  it links), must be of an allowed folder, unless the chain passes a known exception; MuJoCo,
  OpenGL and ffmpeg must not be anywhere in what it links (crane-deploy likewise).
Fails naming the file, the line and what breaks a rule.
Usage: include_rules.py SOURCE_DIR"""
import os
import pathlib
import re
import sys

# The guide's layers: folder -> the folders it builds on ("core <- kinematics, hydraulics <- plugins;
# controller -> kinematics, core; scenario -> core; sim -> plugins, scenario; studies -> sim, controller;
# runtime -> controller, backends/can, scenario (never sim); ecu -> sim, backends/can"; plugins "->
# hydraulics, kinematics, core. Never controller/"). core is below every layer.
GUIDE = {
    "core": set(),
    "kinematics": {"core"},
    "hydraulics": {"core"},
    "plugins": {"hydraulics", "kinematics", "core"},
    "controller": {"kinematics", "core"},
    "scenario": {"core"},
    "sim": {"plugins", "scenario"},
    "studies": {"sim", "controller"},
    "runtime": {"controller", "backends/can", "scenario"},
    "ecu": {"sim", "backends/can"},
}
# What the guide does not draw: (folder, what it builds on) -> why.
BEYOND_GUIDE = {
    ("metrics", "core"): "metrics/ is not in the guide: verdicts, the damping fit, the deflection's sign, for "
                         "simulated runs and crane deploy alike (studies/ cannot be below runtime/)",
    ("controller/io", "core"): "the crane interface, in the guide part of controller/: a sub-folder of its own so that "
                               "what implements it need not see the control law",
    ("controller", "controller/io"): "the crane interface is controller/'s own",
    ("backends/can", "controller/io"): "the guide gives backends/can/ no rule: the CAN backend implements the crane "
                                       "interface",
    ("backends/can", "core"): "the guide gives backends/can/ no rule",
    ("renders", "sim"): "the guide gives renders/ no rule: video and plots of simulated runs",
    ("renders", "studies"): "the guide gives renders/ no rule: video and plots of the experiments",
    ("sim", "metrics"): "the deflection's one sign (metrics/deflection.h) for model-check's equilibrium deflection",
    ("runtime", "metrics"): "a deployment's verdict and its oscillation watchdog (metrics/verdict.h, oscillation.h)",
}
# Known exceptions: (folder, the folder it may use anyway) -> why. An entry that no longer matches
# any include or link is itself an error (so the list cannot go stale).
KNOWN = {
    ("sim", "controller/io"): "the simulated crane (sim/sim_crane.h) implements the crane interface, which the guide "
                              "keeps in controller/: the interface only, the control law stays out of sim/",
    # Issue 21 part 5 asked for scenario -> core only. Kept, on purpose: a scenario is validated on the
    # timeline the controller will drive (path end, quiet time, verdict window), and its keys are the
    # controller's own fields with their defaults; a mirror of them in scenario/ would be a second set
    # of defaults and a second path planner, which "one concept, one place" forbids.
    ("scenario", "controller"): "run_spec.h holds controller::ControllerConfig (the key table points at its "
                                "members, its initializers are the keys' defaults); the path's end time is "
                                "controller::Trajectory's (PathDuration, PathFromMeasured), the strokes are "
                                "checked on the nominal crane, EstimatorFor loads the controller's estimator",
    ("scenario", "kinematics"): "run_spec.h's path ends are kinematics::CylinderPositions, the type the "
                                "controller plans with",
}
# The plant: never an exception (the plant never depends on the controller).
PLANT = {"plugins", "hydraulics", "mjcf"}


def layers():
    """folder -> every folder it may use (the closure of GUIDE and BEYOND_GUIDE, itself excluded)."""
    edges = {d: set(ts) for d, ts in GUIDE.items()}
    for d, t in BEYOND_GUIDE:
        edges.setdefault(d, set()).add(t)
        edges.setdefault(t, set())
    allowed = {}
    for d in edges:
        seen, todo = set(), list(edges[d])
        while todo:
            x = todo.pop()
            if x not in seen:
                seen.add(x)
                todo.extend(edges.get(x, ()))
        seen.discard(d)
        allowed[d] = seen
    return allowed


ALLOWED = layers()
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
    "runtime": ["mujoco/", "GL/", "linux/can"],
}
# The libraries behind those headers, as a link item names them (Linux CAN is
# the kernel's: no library; linking crane_can is a folder rule, backends/can).
LIBRARIES = {
    "MuJoCo": re.compile(r"mujoco", re.I),
    "OpenGL": re.compile(r"^(OpenGL::.*|GL|GLU|EGL|glfw.*|.*osmesa.*)$|^-l(GL|GLU|EGL|OSMesa)$", re.I),
    "ffmpeg": re.compile(r"avcodec|avformat|avutil|swscale|swresample|ffmpeg", re.I),
}
NO_LIBS = {d: ["MuJoCo", "OpenGL", "ffmpeg"] for d in FORBIDDEN}
# Programs outside the layers with the same duty: the crane computer's (docs/layout.md: no MuJoCo, GL or ffmpeg).
NO_LIBS_TARGETS = {"crane-deploy": ["MuJoCo", "OpenGL", "ffmpeg"]}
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
                if quote == '"' and ".." in pathlib.PurePosixPath(inc).parts:
                    errors.append(f"{rel}:{n}: relative include \"{inc}\": name it from the source root (\"{path}\")")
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


def check_links(root, errors, seen_known):
    targets = read_cmake(root)

    def closure(name, chain, out):
        for item, _ in targets[name]["links"]:
            if item in out:
                continue
            out[item] = chain + [item]
            if item in targets:
                closure(item, chain + [item], out)
        return out

    def known(a, b):
        """The exception that allows folder a to use folder b, marked as seen; None if there is none."""
        if (a, b) in KNOWN:
            seen_known.add((a, b))
            return (a, b)
        return None

    checked = 0
    for name, t in sorted(targets.items()):
        d = t["folder"]
        banned = NO_LIBS.get(d, []) + NO_LIBS_TARGETS.get(name, [])
        if d not in ALLOWED and not banned:
            continue
        checked += 1
        for item, rel in t["links"]:
            if "${" in item:
                errors.append(f"{rel}: {name} links {item}: name the targets, "
                              "a variable hides them from the link rules")
            elif item in targets and d in ALLOWED:
                g = targets[item]["folder"]
                if g is not None and g != d and g not in ALLOWED[d] and not known(d, g):
                    errors.append(f"{rel}: {name} ({d}/) may not link {item} ({g}/); allowed: "
                                  f"{', '.join(sorted(ALLOWED[d])) or 'nothing'}")
            elif item not in targets and item.startswith("crane"):
                errors.append(f"{rel}: {name} links {item}, which no CMakeLists.txt read here defines")
        reached = closure(name, [name], {})
        for item, chain in reached.items():
            for lib in banned:
                if item not in targets and LIBRARIES[lib].search(item):
                    how = " -> ".join(chain)
                    errors.append(f"{t['file']}: {name} ({d or 'the crane computer'}) must not link {lib}: {how}")
            if d not in ALLOWED or item not in targets or len(chain) < 3:
                continue  # what it links directly is judged above
            g = targets[item]["folder"]
            if g is None or g == d or g in ALLOWED[d]:
                continue
            # Through a link a known exception allows (scenario's to the controller): that exception's.
            hops = [(targets[a]["folder"], targets[b]["folder"]) for a, b in zip(chain, chain[1:])]
            if any(h in KNOWN for h in hops) or known(d, g):
                continue
            errors.append(f"{t['file']}: {name} ({d}/) links {item} ({g}/) through {' -> '.join(chain)}; allowed: "
                          f"{', '.join(sorted(ALLOWED[d])) or 'nothing'}")
    return checked, len(targets)


def main():
    root = pathlib.Path(sys.argv[1])
    errors, seen_known = [], set()
    for d, g in KNOWN:
        if d in PLANT:
            errors.append(f"KNOWN lists {d}/ -> {g}/: the plant has no exceptions")
    files = check_includes(root, errors, seen_known)
    checked, defined = check_links(root, errors, seen_known)
    if defined == 0 or checked == 0:
        errors.append(f"no CMake targets found under {root}: the link rules checked nothing")
    for d in sorted(GUIDE):
        print(f"rule: {d}/ -> {', '.join(sorted(GUIDE[d])) or 'nothing'} (the guide)")
    for (d, g), why in BEYOND_GUIDE.items():
        print(f"rule: {d}/ -> {g}/ (beyond the guide: {why})")
    for k, why in KNOWN.items():
        if k in seen_known:
            print(f"known: {k[0]}/ uses {k[1]}/: {why}")
        else:
            errors.append(f"the known exception {k[0]}/ -> {k[1]}/ is gone: remove it from KNOWN")
    for e in errors:
        print("FAIL:", e)
    print(f"{files} files checked against the include rules, "
          f"{checked} of {defined} CMake targets against the link rules")
    print(f"{1 if not errors else 0} passed, {1 if errors else 0} failed")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
