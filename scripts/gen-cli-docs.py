#!/usr/bin/python3
"""Keeps the --help texts in docs/cli.md equal to the program's own.

  /usr/bin/python3 scripts/gen-cli-docs.py [--check] [--formsim BIN] [--doc FILE]

Runs `formsim --help` and `formsim VERB --help` for every verb that `formsim --help` lists under
"Subcommands:", and rewrites the fenced block between each pair of markers

  <!-- BEGIN formsim VERB --help -->
  ```text
  ...
  ```
  <!-- END -->

(`<!-- BEGIN formsim --help -->` for the program's own). The program runs with argv[0] =
"formsim", so its usage lines do not name the build folder. A verb without a block gets a new
section at the end of the file. A block whose verb the program no longer has is an error.

--check writes nothing: it prints a unified diff and exits 1 when the file differs from what
would be written (ctest runs it so, as `docs.cli_help`). Exit 2: the program failed or a marker
is malformed.

Default program: build/src/cli/formsim; default file: docs/cli.md, both relative to the
repository (this script's parent folder).
"""

import argparse
import difflib
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
BEGIN = re.compile(r"^<!-- BEGIN formsim (?:(?P<verb>[a-z][a-z0-9-]*) )?--help -->$")
END = "<!-- END -->"


def fail(message):
    print(f"gen-cli-docs: {message}", file=sys.stderr)
    sys.exit(2)


def help_text(formsim, verb):
    args = ["formsim"] + ([verb] if verb else []) + ["--help"]
    try:
        p = subprocess.run(args, executable=formsim, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
    except OSError as e:
        fail(f"cannot run {formsim}: {e.strerror}")
    if p.returncode != 0:
        fail(f"{' '.join(args)} ({formsim}) exited {p.returncode}: {p.stderr}")
    # Trailing blanks carry no meaning and editors strip them.
    return "\n".join(line.rstrip() for line in p.stdout.rstrip("\n").split("\n"))


def verbs_of(top_help):
    verbs, inside = [], False
    for line in top_help.split("\n"):
        if line.strip() == "Subcommands:":
            inside = True
        elif inside:
            m = re.match(r"^  (\S+)", line)
            if m:
                verbs.append(m.group(1))
            elif line.strip() and not line.startswith("    "):
                inside = False
    if not verbs:
        fail("`formsim --help` lists no subcommands")
    return verbs


def block(verb, text):
    name = f"formsim {verb} --help" if verb else "formsim --help"
    return [f"<!-- BEGIN {name} -->", "```text"] + text.split("\n") + ["```", END]


def regenerate(lines, texts):
    """The file's lines with every marked block replaced; missing verbs appended."""
    out, seen, i = [], set(), 0
    while i < len(lines):
        m = BEGIN.match(lines[i])
        if not m:
            out.append(lines[i])
            i += 1
            continue
        verb = m.group("verb") or ""
        try:
            j = lines.index(END, i + 1)
        except ValueError:
            fail(f"line {i + 1}: `{lines[i]}` has no `{END}` after it")
        if any(BEGIN.match(x) for x in lines[i + 1:j]):
            fail(f"line {i + 1}: a BEGIN marker inside this block")
        if verb not in texts:
            fail(f"line {i + 1}: formsim has no verb `{verb}` (its --help lists "
                 f"{', '.join(v for v in texts if v)}); remove the block")
        out += block(verb, texts[verb])
        seen.add(verb)
        i = j + 1
    for verb in texts:
        if verb not in seen:
            while out and out[-1] == "":
                out.pop()
            title = f"formsim {verb}" if verb else "formsim"
            out += ["", f"## `{title}`", ""] + block(verb, texts[verb])
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true", help="print a diff and exit 1 if the file differs")
    ap.add_argument("--formsim", default=str(ROOT / "build/src/cli/formsim"), help="the program")
    ap.add_argument("--doc", default=str(ROOT / "docs/cli.md"), help="the Markdown file")
    a = ap.parse_args(argv[1:])

    doc = pathlib.Path(a.doc)
    old = doc.read_text()
    top = help_text(a.formsim, "")
    texts = {"": top}
    for verb in verbs_of(top):
        texts[verb] = help_text(a.formsim, verb)
    new = "\n".join(regenerate(old.rstrip("\n").split("\n"), texts)) + "\n"

    if a.check:
        if new == old:
            return 0
        sys.stdout.writelines(difflib.unified_diff(
            old.splitlines(True), new.splitlines(True), f"{doc} (as it is)",
            f"{doc} (from {a.formsim} --help)"))
        print(f"\ngen-cli-docs: {doc} differs from the program's --help; regenerate it with\n"
              f"  /usr/bin/python3 scripts/gen-cli-docs.py --formsim {a.formsim}")
        return 1
    if new != old:
        tmp = doc.with_name(doc.name + ".partial")
        tmp.write_text(new)
        tmp.replace(doc)
        print(f"gen-cli-docs: {doc} rewritten")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
