"""The repository is self-contained in its citations.

Code, READMEs and configs cite the papers by the keys of ``docs/papers.md`` (``[cleg] Table 2``),
never by documents outside the repository: the spec-sheet digest, the paper files' names, paths
into a sibling checkout or issue numbers. The patterns are built from pieces so that this file
does not match them itself.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAPERS = ROOT / "docs" / "papers.md"
TEXT_SUFFIXES = (".py", ".md", ".yaml", ".toml", ".txt")

#: Hex ids of the five paper files, in two halves so that this file does not spell them out.
_SEED_HEX = [
    a + b
    for a, b in (
        ("4615f409", "040da4ed"),
        ("887539c6", "ddafb82a"),
        ("6bf09e84", "a3b9aad8"),
        ("aa8f4f82", "53df3b9d"),
        ("f6974075", "6a47e0ec"),
    )
]

_LOCATION = r"(?:Sec|Eqs?|Tables?|Figs?|App\w*|Def\w*|Theorem|Prop\w*)\b"
FORBIDDEN = {
    "spec-sheet digest": re.compile(re.escape("SYSTEMS" + ".md")),
    "sibling checkout path": re.compile(re.escape(".." + "/" + "shared")),
    "shared folder document": re.compile("shared" + r"/(seeds\b|[A-Z]+\.md)"),
    "paper file id": re.compile("|".join(re.escape(h) for h in _SEED_HEX)),
    "paper file prefix": re.compile(r"(?<![\w.])0" + r"0[0-4] " + _LOCATION),
    "issue number": re.compile("[Ii]" + r"ssue #?[0-9]"),
}

#: ``[key]`` in a citation: a lower-case key followed by a paper location.
_KEY = r"\[([a-z][a-z0-9_]*)\]"
_CITED_KEY = re.compile(_KEY + r" (?=" + _LOCATION + ")")
_SOURCE = re.compile(r"\bsource\s*=\s*\(?\s*((?:f?\"[^\"\n]*\"\s*)+)")


def _tracked_text_files() -> list[Path]:
    try:
        out = subprocess.run(
            ["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, text=True, check=True
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    paths = [ROOT / p for p in out.split("\0") if p.endswith(TEXT_SUFFIXES)]
    # The key list and this test are checked too, also before they are first committed.
    paths += [p for p in (PAPERS, Path(__file__).resolve()) if p not in paths]
    return [p for p in paths if p.is_file()]


def _defined_keys() -> set[str]:
    return set(re.findall(r"^\|\s*`" + _KEY + "`", PAPERS.read_text(), flags=re.MULTILINE))


def _rel(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


def test_papers_file_defines_the_keys() -> None:
    keys = _defined_keys()
    for key in ("centipede", "exo12", "human34", "cleg", "child"):
        assert key in keys, key
    for key in ("deleva1996", "jensen1989", "winter2009", "perry"):
        assert key in keys, key


def test_no_references_outside_the_repository() -> None:
    files = _tracked_text_files()
    hits = []
    for path in files:
        for i, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            for what, pattern in FORBIDDEN.items():
                if pattern.search(line):
                    hits.append(f"{_rel(path)}:{i}: {what}: {line.strip()}")
    assert not hits, "external references:\n" + "\n".join(hits)


def test_every_cited_key_is_defined() -> None:
    keys = _defined_keys()
    files = _tracked_text_files()
    bad = []
    n_sources = 0
    for path in files:
        text = path.read_text(errors="replace")
        if _rel(path).startswith("biosim/") and path.suffix == ".py":
            for m in _SOURCE.finditer(text):
                n_sources += 1
                for key in re.findall(_KEY, m.group(1)):
                    if key not in keys:
                        line = text.count("\n", 0, m.start()) + 1
                        bad.append(f"{_rel(path)}:{line}: source= cites [{key}]")
        for i, line in enumerate(text.splitlines(), 1):
            for key in _CITED_KEY.findall(line):
                placeholder = path == PAPERS and key == "key"  # the convention text
                if key not in keys and not placeholder:
                    bad.append(f"{_rel(path)}:{i}: cites [{key}]")
    assert n_sources > 0, "found no PaperCheck source= strings in biosim/"
    assert not bad, "keys not defined in docs/papers.md:\n" + "\n".join(bad)
