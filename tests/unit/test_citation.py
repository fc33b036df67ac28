"""CITATION.cff and LICENSE: the citation metadata load and agree with the package."""

import tomllib
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]


def test_citation_file_loads_and_agrees_with_the_package():
    cff = yaml.safe_load((REPO / "CITATION.cff").read_text(encoding="utf-8"))
    project = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    assert cff["cff-version"] == "1.2.0"
    assert cff["type"] == "software"
    assert cff["title"] == project["name"] == "viscoimpact"
    assert cff["version"] == project["version"]
    assert cff["authors"] == [{"name": "viscoimpact developers"}]
    (article,) = cff["references"]
    assert article["title"].lower() == "collision of polymer particle with rigid barrier"
    assert (article["journal"], article["volume"], str(article["issue"])) == (
        "Inzhenerno-Fizicheskii Zhurnal", 51, "6")
    assert (article["start"], article["end"], article["year"]) == (909, 916, 1986)
    assert "Journal of Engineering Physics" in article["notes"]


def test_license_is_the_one_the_citation_names():
    text = (REPO / "LICENSE").read_text(encoding="utf-8")
    cff = yaml.safe_load((REPO / "CITATION.cff").read_text(encoding="utf-8"))
    assert cff["license"] == "MIT" and text.startswith("MIT License")
    assert "Copyright (c) 2026 viscoimpact developers" in text
