#!/usr/bin/env python3
"""Every command shown in README.md runs, and every option it names exists.

Usage: readme_commands.py MIXTOOL SOURCE_DIR [MARKDOWN ...]

Commands: in a fenced block, a line `$ mixtool ...` (continued by a trailing backslash) is
run with bash from a scratch directory holding a link to SOURCE_DIR/datasets and a copy of
SOURCE_DIR/examples, with
MIXTOOL's directory first on PATH, stdout and stderr together. It must exit 0 (an example
of a failing command shows the status itself: `...; echo "exit status $?"`). The lines
shown under it, up to the next command or the end of the block, must appear in its output
in that order, except lines holding an ellipsis (… or ...), which stand for omitted text.

Options: every `--option` named in a README section about `mixtool X` (in inline code or in
a command) must appear in `mixtool X --help` (both `dem` subcommands for `mixtool dem`);
elsewhere in the README it must appear in the help of some subcommand. Only the README's
commands are run; further MARKDOWN files (docs/) get the option check only.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

OPTION = re.compile(r"(?<![\w-])--[A-Za-z][A-Za-z0-9-]*")
SUBCOMMANDS = ["anova", "tukey", "pearson", "compaction", "mastercurve", "volumetrics",
               "gradation", "blend", "report", "init", "design", "dem predict", "dem calibrate"]
# Options of other programs that the docs name in passing (cmake --install, ctest, cpack).
OTHER_PROGRAMS = {"--prefix", "--component", "--install", "--preset", "--build", "--target",
                  "--test-dir", "--output-on-failure",
                  "--oversubscribe",                                  # mpirun
                  "--headless", "--dump-dom", "--print-to-pdf", "--no-sandbox",  # chromium
                  "--formt"}  # docs/io.md's example of a misspelt option


def helps(mixtool):
    """Option names accepted by each subcommand, from its --help."""
    out = {}
    for sub in SUBCOMMANDS:
        text = subprocess.run([mixtool, *sub.split(), "--help"], capture_output=True,
                              text=True, check=True).stdout
        out[sub] = set(OPTION.findall(text)) | {"--help"}
    top = subprocess.run([mixtool, "--help"], capture_output=True, text=True, check=True).stdout
    out[""] = set(OPTION.findall(top)) | {"--help", "--version"}
    return out


def section_subcommands(heading):
    """The subcommands a '### `mixtool X`' heading is about (None for other sections)."""
    m = re.search(r"`mixtool (dem|\w+)", heading)
    if not m:
        return None
    return ["dem predict", "dem calibrate"] if m.group(1) == "dem" else [m.group(1)]


def command_subcommand(cmd):
    words = cmd.split()
    if len(words) > 2 and words[1] == "dem":
        return "dem " + words[2]
    return words[1] if len(words) > 1 else ""


def parse(path):
    """(commands, option uses): commands as (line, command, expected lines); option uses
    as (line, option, subcommands or None)."""
    commands, options = [], []
    section = None
    in_block = False
    current = None
    lines = open(path, encoding="utf-8").read().split("\n")
    i = 0
    while i < len(lines):
        line = lines[i]
        lineno = i + 1
        if line.startswith("```"):
            in_block = not in_block
            if current:
                commands.append(current)
                current = None
            i += 1
            continue
        if not in_block:
            if line.startswith("#"):
                section = section_subcommands(line)
            for span in re.findall(r"`([^`]+)`", line):
                for opt in OPTION.findall(span):
                    if span.lstrip().startswith(("cmake", "cpack", "ctest", "gnuplot", "./build.sh")):
                        continue
                    options.append((lineno, opt, section))
            i += 1
            continue
        if line.startswith("$ "):
            if current:
                commands.append(current)
            cmd = line[2:]
            while cmd.endswith("\\") and i + 1 < len(lines):
                i += 1
                cmd = cmd[:-1] + " " + lines[i].strip()
            current = (lineno, cmd, [])
            if cmd.startswith("mixtool "):
                sub = command_subcommand(cmd)
                for opt in OPTION.findall(cmd.split(";")[0]):
                    options.append((lineno, opt, [sub]))
        elif current:
            current[2].append(line.rstrip())
        i += 1
    return commands, options


def check_options(path, options, accepted):
    failures = []
    every = set().union(*accepted.values())
    for lineno, opt, subs in options:
        if opt in OTHER_PROGRAMS:
            continue
        if subs is None:
            if opt not in every:
                failures.append(f"{path}:{lineno}: {opt} is not an option of any subcommand")
        elif not any(opt in accepted.get(s, set()) for s in subs):
            failures.append(f"{path}:{lineno}: {opt} is not in 'mixtool {' / '.join(subs)} --help'")
    return failures


def run_commands(path, commands, mixtool, source_dir):
    failures = []
    env = dict(os.environ)
    env["PATH"] = os.path.dirname(os.path.abspath(mixtool)) + os.pathsep + env.get("PATH", "")
    with tempfile.TemporaryDirectory(prefix="readme_commands.") as scratch:
        os.symlink(os.path.join(source_dir, "datasets"), os.path.join(scratch, "datasets"))
        # A copy, not a link: the README's `mixtool init ... --force` rewrites a project file.
        shutil.copytree(os.path.join(source_dir, "examples"), os.path.join(scratch, "examples"))
        for lineno, cmd, expected in commands:
            if not cmd.startswith("mixtool "):
                failures.append(f"{path}:{lineno}: not a mixtool command: {cmd}")
                continue
            print(f"{path}:{lineno}: $ {cmd}", flush=True)
            proc = subprocess.run(["bash", "-c", cmd], cwd=scratch, env=env, stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True, timeout=1200)
            got = [l.rstrip() for l in proc.stdout.split("\n")]
            if proc.returncode != 0:
                failures.append(f"{path}:{lineno}: exit status {proc.returncode}: {cmd}\n{proc.stdout}")
                continue
            at = 0
            for want in expected:
                if not want or "…" in want or "..." in want:
                    continue
                try:
                    at = got.index(want, at) + 1
                except ValueError:
                    failures.append(f"{path}:{lineno}: output line not found (in order): {want!r}\n"
                                    f"--- actual output ---\n{proc.stdout}")
                    break
    return failures


def main():
    mixtool, source_dir = sys.argv[1], sys.argv[2]
    readme = os.path.join(source_dir, "README.md")
    accepted = helps(mixtool)
    commands, options = parse(readme)
    if not commands:
        print(f"{readme}: no commands found")
        return 1
    failures = check_options(readme, options, accepted)
    for doc in sys.argv[3:]:
        failures += check_options(doc, parse(doc)[1], accepted)
    failures += run_commands(readme, commands, mixtool, source_dir)
    for f in failures:
        print("FAIL", f)
    print(f"{len(commands)} commands, {len(options)} option names checked; {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
