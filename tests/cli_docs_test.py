#!/usr/bin/env python3
"""docs/cli.md against the programs' own help (ctest Docs.CliReferenceMatchesHelp).

Every subcommand of `crane --help` has a section `## crane SUB` in docs/cli.md, and
every section names a subcommand; every option `crane SUB --help` lists appears in
its section as `--name`, and every `--name` a section mentions is an option of that
subcommand (a section talks about its own options only). crane-deploy's subcommands
are crane's of the same name: the same options (their section serves both). The
top-level options (`crane --help`) belong to the section `## crane`.

The check proves it can fail on every run: a copy of the document with one option
taken out of a section and a made-up option added to another must give exactly
those two errors.
Usage: cli_docs_test.py CRANE CRANE_DEPLOY DOCS_CLI_MD
"""
import re
import subprocess
import sys

OPTION = re.compile(r"(?<![\w-])--[a-z][a-z0-9-]*")


def help_text(program, *args):
    r = subprocess.run([program, *args, "--help"], capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        sys.exit(f"FAIL: {program} {' '.join(args)} --help exited {r.returncode}: {r.stderr}")
    return r.stdout


def options(text):
    """The options a CLI11 help lists: the names at the start of its option lines."""
    found = set()
    for line in text.splitlines():
        m = re.match(r"^\s+(-\w,\s*)?(--[a-z][a-z0-9-]*(?:,\s*--[a-z][a-z0-9-]*)*)", line)
        if m:
            found.update(OPTION.findall(m.group(2)))
    found.discard("--help")
    return found


def subcommands(text):
    parts = re.split(r"^subcommands:\s*$", text, maxsplit=1, flags=re.M | re.I)
    section = parts[1] if len(parts) == 2 else ""
    return [m.group(1) for m in re.finditer(r"^\s+([a-z][a-z0-9-]*)\s", section, re.M)]


def sections(doc):
    """{'crane': text, 'crane run': text, ...} from the document's '## crane ...' headings."""
    out, name = {}, None
    for line in doc.splitlines():
        m = re.match(r"^## (crane(?: [a-z][a-z0-9-]*)?)\s*$", line)
        if m:
            name = m.group(1)
            out[name] = ""
        elif line.startswith("## "):
            name = None
        elif name:
            out[name] += line + "\n"
    return out


def check(doc, expected):
    errors = []
    got = sections(doc)
    for name, opts in expected.items():
        if name not in got:
            errors.append(f"docs/cli.md has no section '## {name}'")
            continue
        mentioned = set(OPTION.findall(got[name])) - {"--help"}
        for o in sorted(opts - mentioned):
            errors.append(f"'## {name}' does not mention {o} ({name} --help lists it)")
        for o in sorted(mentioned - opts):
            errors.append(f"'## {name}' mentions {o}, which {name} --help does not list")
    for name in sorted(set(got) - set(expected)):
        errors.append(f"docs/cli.md has a section '## {name}' for no subcommand")
    return errors


def main():
    crane, deploy, path = sys.argv[1:4]
    top = help_text(crane)
    subs = subcommands(top)
    if len(subs) < 10:
        sys.exit(f"FAIL: found only {subs} in crane --help")
    expected = {"crane": options(top)}
    for s in subs:
        expected[f"crane {s}"] = options(help_text(crane, s)) - {"--help-all"}  # crane's own, shown in each
    errors = []
    deploy_subs = subcommands(help_text(deploy))
    if not deploy_subs:
        errors.append("crane-deploy --help lists no subcommand")
    for s in deploy_subs:
        if s not in subs:
            errors.append(f"crane-deploy {s} is no crane subcommand (docs/cli.md documents it as crane's)")
        elif options(help_text(deploy, s)) != expected[f"crane {s}"]:
            errors.append(f"crane-deploy {s} and crane {s} differ in their options: "
                          f"{sorted(options(help_text(deploy, s)) ^ expected['crane ' + s])}")
    doc = open(path, encoding="utf-8").read()
    errors += check(doc, expected)
    n = sum(len(v) for v in expected.values())
    # The check can fail: one option taken out of a section, a made-up one added to another.
    name, opts = next((k, v) for k, v in expected.items() if k != "crane" and v)
    gone = sorted(opts)[0]
    sec = sections(doc)
    if name in sec:
        planted = doc.replace(sec[name], OPTION.sub(lambda m: "" if m.group(0) == gone else m.group(0), sec[name]))
        other = next(k for k in expected if k not in ("crane", name))
        planted = planted.replace(f"## {other}\n", f"## {other}\n`--no-such-option`\n", 1)
        want = {f"'## {name}' does not mention {gone} ({name} --help lists it)",
                f"'## {other}' mentions --no-such-option, which {other} --help does not list"}
        seen = set(check(planted, expected)) - set(errors)
        if seen != want:
            errors.append(f"the check does not catch a planted change: expected {sorted(want)}, got {sorted(seen)}")
    for e in errors:
        print("FAIL:", e)
    if errors:
        return 1
    print(f"ok: docs/cli.md documents {len(expected) - 1} subcommands and {n} options, each as --help lists it; "
          f"crane-deploy's {', '.join(deploy_subs)} are crane's; a planted change is caught")
    return 0


if __name__ == "__main__":
    sys.exit(main())
