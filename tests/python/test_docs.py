"""The documents against the program: the README's worked example byte for byte, every
`--json` key and every CLI option documented, every cited theory section present, every
scenario shown in the documents valid, and no reference to files outside the repository."""
import json
import os
import re
import subprocess

import pytest

import adrcert
from conftest import CLI, SOURCE_DIR, shipped

DOCS = os.path.join(SOURCE_DIR, "docs")
COMMANDS = ["certify", "bandwidth", "region", "simulate", "crosscheck", "tune"]


def read(*path):
    with open(os.path.join(SOURCE_DIR, *path), encoding="utf-8") as f:
        return f.read()


def run(args):
    p = subprocess.run([CLI, *args], capture_output=True, text=True, check=False,
                       cwd=SOURCE_DIR)
    return p.returncode, p.stdout, p.stderr


def repository_files():
    """Every file of the checkout that git tracks or would track (build trees excluded)."""
    try:
        out = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"],
                             capture_output=True, text=True, check=True, cwd=SOURCE_DIR).stdout
        return [f for f in out.splitlines() if os.path.isfile(os.path.join(SOURCE_DIR, f))]
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")


# --- README ---------------------------------------------------------------------------------

def fenced_blocks(text):
    """(info string, content) of every fenced code block."""
    blocks, info, lines = [], None, []
    for line in text.split("\n"):
        if line.startswith("```"):
            if info is None:
                info, lines = line[3:].strip(), []
            else:
                blocks.append((info, "".join(x + "\n" for x in lines)))
                info = None
        elif info is not None:
            lines.append(line)
    assert info is None, "an unclosed code block"
    return blocks


def shell_examples(text):
    """(command line, expected output) of every plain fenced block that starts with
    `$ build/bin/adrcert`."""
    out = []
    for info, block in fenced_blocks(text):
        first, _, rest = block.partition("\n")
        if info == "" and first.startswith("$ build/bin/adrcert"):
            out.append((first[2:], rest))
    return out


@pytest.mark.parametrize("document", [("README.md",), ("docs", "results.md")])
def test_shown_output_is_the_program_output_byte_for_byte(document):
    """The README's worked example and the results' command blocks, run as shown."""
    examples = shell_examples(read(*document))
    assert len(examples) >= 2
    for command, expected in examples:
        args = command.split()[1:]
        rc, stdout, _ = run(args)
        assert rc == 0, command
        assert stdout == expected, f"{document[-1]}: the block of `{command}` differs from its output"


def test_readme_is_short():
    assert len(read("README.md").splitlines()) <= 300


# --- references -----------------------------------------------------------------------------

def test_no_file_refers_to_documents_outside_the_repository():
    outside = ["../" + "shared", "MATH" + ".md", "INTERFACES" + ".md"]
    offenders = []
    for f in repository_files():
        try:
            text = read(f)
        except UnicodeDecodeError:
            continue
        offenders += [f"{f}: {o}" for o in outside if o in text]
    assert not offenders


def theory_sections():
    return {int(m) for m in re.findall(r"^## (\d+)\. ", read("docs", "theory.md"), flags=re.M)}


def test_every_cited_theory_section_exists():
    sections = theory_sections()
    assert sections == set(range(1, 14))
    cited = 0
    pattern = re.compile(r"theory(?:\.md)? §(\d+)((?:[–,-] ?§?\d+)*)")
    for f in repository_files():
        try:
            text = read(f)
        except UnicodeDecodeError:
            continue
        for first, rest in pattern.findall(text):
            for n in [first] + re.findall(r"\d+", rest):
                assert int(n) in sections, f"{f} cites theory §{n}"
                cited += 1
    assert cited >= 200


# --- JSON keys ------------------------------------------------------------------------------

def json_sections():
    """The text of docs/json.md's section for each command, with the shared keys."""
    text = read("docs", "json.md")
    parts = re.split(r"^## ", text, flags=re.M)
    common = next(p for p in parts if p.startswith("Keys common"))
    out = {}
    for p in parts:
        m = re.match(r"`(\w+) --json`", p)
        if m:
            out[m.group(1)] = p + common
    return out


def keys(value, path=""):
    """Every key path of a JSON value (`a.b`, `a.list[].c`); the echoed input is not walked."""
    if isinstance(value, dict):
        for k, v in value.items():
            p = f"{path}.{k}" if path else k
            yield p
            if k not in ("scenario", "settings"):
                yield from keys(v, p)
    elif isinstance(value, list):
        for v in value:
            if isinstance(v, (dict, list)):
                yield from keys(v, path + "[]")


ROBUST_SAMPLED = {
    "plant": {"B": 1.0, "T": 0.1}, "gains": {"omega": 4.0, "kappa": 0.1},
    "uncertainty": {"B_scale": [0.8, 1.25], "T": [0.05, 0.1]},
    "disturbance": {"friction": {"fc": 0.01, "ft": 10},
                    "q": {"type": "sine", "amplitude": 0.1, "omega": 2}},
    "simulation": {"mode": "sampled", "sample_rate": 1000, "t_final": 5}}


def emitted_keys(tmp_path):
    robust = tmp_path / "robust_sampled.json"
    robust.write_text(json.dumps(ROBUST_SAMPLED))
    runs = []
    for scenario in [None, str(robust)] + shipped():
        for command in ["certify", "bandwidth", "simulate", "crosscheck"]:
            runs.append([command] + ([scenario] if scenario else []))
    runs += [["region", "--omega", "0.1:1000:6", "--kappa", "0.01:1:2"],
             ["region", str(robust), "--omega", "0.1:1000:6", "--kappa", "0.01:1:2"],
             ["tune", "--max-seconds", "5"], ["crosscheck", "--worst-case"],
             ["simulate", "--max-seconds", "1e-6"]]
    found = {}
    for args in runs:
        rc, stdout, stderr = run(args + ["--json", "--quiet"])
        assert rc == 0, (args, stderr)
        found.setdefault(args[0], set()).update(keys(json.loads(stdout)))
    return found, len(runs)


def test_every_json_key_is_documented(tmp_path):
    sections = json_sections()
    assert set(sections) == set(COMMANDS)
    found, count = emitted_keys(tmp_path)
    assert count >= 90
    missing = []
    for command, paths in found.items():
        doc = sections[command]
        for path in paths:
            top, leaf = path.split(".")[0], path.split(".")[-1].replace("[]", "")
            if f"`{top}" not in doc and f" {top}." not in doc:
                missing.append(f"{command}: {path} (section `{top}`)")
            elif not re.search(r"[`{,. ]" + re.escape(leaf) + r"[`},. \[]", doc):
                missing.append(f"{command}: {path}")
    assert not missing, "undocumented keys in docs/json.md:\n" + "\n".join(sorted(missing))


# --- CLI options ----------------------------------------------------------------------------

def test_every_cli_option_is_documented():
    doc = read("docs", "cli.md")
    checked = 0
    for command in [None] + COMMANDS:
        rc, stdout, _ = run(([command] if command else []) + ["--help"])
        assert rc == 0
        for option in set(re.findall(r"^\s+(?:-\w,)?(--[\w-]+)", stdout, flags=re.M)):
            if option != "--help":
                assert f"`{option}" in doc, f"{command or 'adrcert'} {option} not in docs/cli.md"
                checked += 1
    assert checked >= 20


# --- scenarios in the documents -------------------------------------------------------------

def test_every_scenario_in_the_documents_is_valid():
    checked = 0
    for f in ["README.md"] + [os.path.join("docs", d) for d in sorted(os.listdir(DOCS)) if d.endswith(".md")]:
        for info, block in fenced_blocks(read(f)):
            if info != "json":
                continue
            try:
                value = json.loads(block)
            except json.JSONDecodeError:
                value = json.loads("{" + block + "}")  # a fragment: one member of a scenario
            if "plant" in value:
                understood = adrcert.scenario(value)
                assert understood["n"] == len(understood["T"])
                checked += 1
    assert checked >= 3
