"""requirements.lock pins every dependency that pyproject.toml names, at a version its range
allows, and `make setup` installs from it: CI runs the versions the goldens were made with."""
from __future__ import annotations

import re
import tomllib
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[1]


def locked() -> dict[str, str]:
    pins = {}
    for line in (ROOT / "requirements.lock").read_text().splitlines():
        if line and not line.startswith("#"):
            name, sep, version = line.partition("==")
            assert sep and re.fullmatch(r"[0-9][0-9A-Za-z.+!-]*", version), f"not an exact pin: {line!r}"
            pins[canonicalize_name(name)] = version
    return pins


def declared() -> list[Requirement]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    extras = project["optional-dependencies"]
    return [Requirement(r) for r in project["dependencies"] + extras["test"] + extras["fuzz"]]


def test_every_declared_dependency_is_pinned_within_its_range() -> None:
    pins = locked()
    problems = []
    for req in declared():
        version = pins.get(canonicalize_name(req.name))
        if version is None:
            problems.append(f"{req.name}: not in requirements.lock")
        elif not req.specifier.contains(version, prereleases=True):
            problems.append(f"{req.name}=={version} is outside {req.specifier}")
    assert not problems, problems


def test_the_lock_holds_each_package_once_and_not_orc_itself() -> None:
    lines = [ln for ln in (ROOT / "requirements.lock").read_text().splitlines() if ln and not ln.startswith("#")]
    names = [canonicalize_name(ln.partition("==")[0]) for ln in lines]
    assert len(names) == len(set(names)) and "orc" not in names and len(names) > 30


def test_setup_installs_the_lock_and_orc_without_resolving() -> None:
    make = (ROOT / "Makefile").read_text()
    recipe = make.split("$(STAMP): pyproject.toml $(LOCK)\n", 1)[1].split("\n\n", 1)[0]
    assert "pip install -q -r $(LOCK)" in recipe
    assert "--no-deps" in recipe and "-e ." in recipe
    assert "'.[test,fuzz]'" not in recipe  # that would resolve the newest versions again
