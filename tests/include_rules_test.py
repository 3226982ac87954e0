"""tests/include_rules.py catches what it claims to: a copy of this tree's
layer folders (their sources and CMakeLists.txt) passes, and the same copy with
one violation each fails naming it: the guide's layers (runtime -> sim, ecu ->
studies), relative includes (one that climbs into a forbidden folder, one that
climbs at all), the CMake link graph (a forbidden project target directly and
through another target, MuJoCo directly and through another target, a variable
hiding the targets), and a known exception that no longer holds.
Usage: include_rules_test.py SOURCE_DIR"""
import pathlib
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import include_rules  # noqa: E402

# name -> (file, text to append or (old, new) to replace, what the check must say)
VIOLATIONS = {
    "relative include into a forbidden folder": (
        "plugins/attributes.cc", '#include "../controller/paper_parameters.h"\n',
        'plugins/attributes.cc:{n}: plugins/ may not include controller/ ("../controller/paper_parameters.h, '
        'that is controller/paper_parameters.h")'),
    "relative include from a sub-folder up to its parent": (
        "controller/io/crane_io.cc", '#include "../deflection_controller.h"\n',
        'controller/io/crane_io.cc:{n}: controller/io/ may not include controller/'),
    "relative include out of the tree": (
        "core/errors.h", '#include "../../elsewhere.h"\n', 'core/errors.h:{n}: "../../elsewhere.h" climbs out'),
    "hydraulics linking MuJoCo": (
        "hydraulics/CMakeLists.txt", ("PRIVATE $<BUILD_INTERFACE:crane_warnings>", "PRIVATE mujoco::mujoco"),
        "crane_hydraulics (hydraulics) must not link MuJoCo: crane_hydraulics -> mujoco::mujoco"),
    "controller linking OpenGL": (
        "controller/CMakeLists.txt", ("PRIVATE nlohmann_json::nlohmann_json", "PRIVATE OpenGL::GL"),
        "crane_controller (controller) must not link OpenGL: crane_controller -> OpenGL::GL"),
    "plugins linking the controller": (
        "plugins/CMakeLists.txt", ("crane::core crane::hydraulics", "crane::core crane::controller crane::hydraulics"),
        "crane_plugins_static (plugins/) may not link crane_controller (controller/)"),
    "MuJoCo through another target": (
        "kinematics/CMakeLists.txt", ("PUBLIC Eigen3::Eigen", "PUBLIC Eigen3::Eigen crane::plugins"),
        "crane_controller (controller) must not link MuJoCo: crane_controller -> crane_kinematics -> "
        "crane_plugins_static -> mujoco::mujoco"),
    "the crane computer's program linking MuJoCo": (
        "apps/CMakeLists.txt", ("target_link_libraries(crane-deploy PRIVATE crane_cli_base",
                                "target_link_libraries(crane-deploy PRIVATE crane_cli_base crane::sim"),
        "crane-deploy (the crane computer) must not link MuJoCo: crane-deploy -> crane_sim -> crane_plugins_static -> "
        "mujoco::mujoco"),
    "runtime including the simulation": (
        "runtime/deploy.cc", '#include "sim/model.h"\n', 'runtime/deploy.cc:{n}: runtime/ may not include sim/'),
    "the scenario including the metrics": (
        "scenario/run_spec.h", '#include "metrics/verdict.h"\n',
         'scenario/run_spec.h:{n}: scenario/ may not include metrics/'),
    "the ECU including the studies": (
        "ecu/ecu_sim.cc", '#include "studies/lockstep.h"\n', 'ecu/ecu_sim.cc:{n}: ecu/ may not include studies/'),
    "a relative include into an allowed folder": (
        "sim/plant.cc", '#include "../scenario/run_spec.h"\n',
        'sim/plant.cc:{n}: relative include "../scenario/run_spec.h": name it from the source root '
        '("scenario/run_spec.h")'),
    "sim linking the controller": (
        "sim/CMakeLists.txt", ("crane::interface crane::scenario", "crane::controller crane::scenario"),
        "crane_sim (sim/) may not link crane_controller (controller/)"),
    "the plant reaching the controller through another target": (
        "hydraulics/CMakeLists.txt", ("PRIVATE $<BUILD_INTERFACE:crane_warnings>",
                                      "PUBLIC crane::controller PRIVATE $<BUILD_INTERFACE:crane_warnings>"),
        "crane_plugins_static (plugins/) links crane_controller (controller/) through crane_plugins_static -> "
        "crane_hydraulics -> crane_controller"),
    "a known exception that no longer holds": (
        [("sim/sim_crane.h", '#include "controller/io/crane_io.h"\n', ""),
         ("sim/sensors.h", '#include "controller/io/crane_io.h"\n', ""),
         ("sim/CMakeLists.txt", "crane::kinematics crane::interface crane::scenario",
          "crane::kinematics crane::scenario")],
        "the known exception sim/ -> controller/io/ is gone: remove it from KNOWN"),
    "a variable in a link line": (
        "scenario/CMakeLists.txt", ("PRIVATE fmt::fmt yaml-cpp", "PRIVATE fmt::fmt yaml-cpp ${EXTRA_LIBS}"),
        "crane_scenario links ${EXTRA_LIBS}: name the targets"),
}


def copy_tree(src, dst):
    keep = set(include_rules.SOURCES) | {".txt"}
    for d in list(include_rules.ALLOWED) + ["apps"]:
        for f in (src / d).rglob("*"):
            if f.is_file() and f.suffix in keep and (f.suffix != ".txt" or f.name == "CMakeLists.txt"):
                (dst / f.relative_to(src)).parent.mkdir(parents=True, exist_ok=True)
                shutil.copy(f, dst / f.relative_to(src))
    shutil.copy(src / "CMakeLists.txt", dst / "CMakeLists.txt")


def run(root):
    p = subprocess.run([sys.executable, str(pathlib.Path(__file__).parent / "include_rules.py"), str(root)],
                       capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def main():
    src = pathlib.Path(sys.argv[1])
    failed = 0
    with tempfile.TemporaryDirectory(prefix="crane-include-rules.") as tmp:
        clean = pathlib.Path(tmp) / "clean"
        copy_tree(src, clean)
        code, out = run(clean)
        if code != 0:
            print(f"FAIL: the unchanged copy does not pass (exit {code}):\n{out}")
            return 1
        print(f"ok: the unchanged copy passes: {next(ln for ln in out.splitlines() if 'files checked' in ln)}")
        for i, (name, spec) in enumerate(VIOLATIONS.items()):
            rel, change, expect = spec if len(spec) == 3 else (spec[0], None, spec[1])
            tree = pathlib.Path(tmp) / f"v{i}"
            shutil.copytree(clean, tree)
            # One change (append, or replace in one file), or several replacements in several files.
            edits = rel if isinstance(rel, list) else [(rel, *change) if isinstance(change, tuple) else (rel, change)]
            stale = False
            for edit in edits:
                f = tree / edit[0]
                text = f.read_text()
                if len(edit) == 3:
                    if edit[1] not in text:
                        print(f"FAIL: {name}: '{edit[1]}' is not in {edit[0]} any more: update this test")
                        stale = True
                        break
                    text = text.replace(edit[1], edit[2], 1)
                else:
                    text += edit[1]
                f.write_text(text)
            if stale:
                failed += 1
                continue
            expect = expect.replace("{n}", str(len(text.splitlines())))  # an appended include is the last line
            code, out = run(tree)
            if code == 1 and expect in out:
                print(f"ok: {name}: exit 1, {next(line for line in out.splitlines() if expect in line)}")
            else:
                print(f"FAIL: {name}: exit {code}, expected a line with '{expect}':\n{out}")
                failed += 1
    print(f"{len(VIOLATIONS) + 1 - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
