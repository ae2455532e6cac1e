"""``hps-gym --version`` and ``hps-gym list``."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import hps_gym
from hps_gym import cli, listing, params, roads


def test_version(capsys) -> None:
    assert cli.main(["--version"]) == 0
    assert capsys.readouterr().out == f"hps-gym {hps_gym.__version__}\n"
    from importlib import metadata

    assert metadata.version("hps-gym") == hps_gym.__version__


def test_list_shows_presets_plants_roads_agents_and_configs(capsys) -> None:
    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    for name in params.AXLES + params.LOADS + params.GAS_MODELS:
        assert f"\n  {name} " in out
    for kind in roads.REQUIRED_KEYS:
        assert f"\n  {kind} " in out
    assert "required: class, speed;" in out and "dx=0.05" in out
    agents_section = out.split("shipped agents:\n", 1)[1].split("\n\n", 1)[0]
    for name in ("sensors-v2", "preview-v2", "td3-long", "td3"):
        assert f"  {name} " in agents_section and f"load_pretrained({name!r})" in out
    import yaml

    shipped = Path(hps_gym.__file__).resolve().parents[1] / "agents" / "pretrained"
    best = yaml.safe_load((shipped / "sensors-v2" / "agent.yml").read_text())["training"]["best"]
    assert f"validation objective {best['val_objective']:+.1f} % vs passive" in agents_section
    assert "configs/td3.yml" in out and "configs/search/ppo.yml" in out


def test_a_new_plant_and_a_new_road_key_appear_by_themselves(monkeypatch) -> None:
    monkeypatch.setattr(params, "PLANTS", ("paper", "field"), raising=False)
    assert listing.sections()["plants"] == [("paper", ""), ("field", "")]
    monkeypatch.setattr(params, "PLANTS", {"paper": "the paper", "field": "measured"},
                        raising=False)
    assert ("field", "measured") in listing.sections()["plants"]


def test_one_section_and_an_unknown_one(capsys) -> None:
    assert cli.main(["list", "road"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("road types") and "axles" not in out
    assert cli.main(["list", "nothing"]) == 2
    assert "sections: ['axles'" in capsys.readouterr().err
    for query, title in (("roads", "road types"), ("agents", "shipped agents"),
                         ("config", "configs")):  # a word of the title, singular or plural
        assert cli.main(["list", query]) == 0, query
        assert capsys.readouterr().out.startswith(title), query


def test_without_the_agents_entry_point_the_sections_say_how_to_get_them(monkeypatch) -> None:
    monkeypatch.setattr(listing.metadata, "entry_points", lambda group: [])
    found = listing.sections()
    assert found["shipped agents"][0][0] == "(none)"
    assert "pip install -e '.[agents]'" in found["configs"][0][1]


def test_a_broken_entry_point_is_listed_not_fatal(monkeypatch) -> None:
    class Broken:
        name, value = "other", "nowhere:entries"

        def load(self):
            raise ImportError("no module named nowhere")

    monkeypatch.setattr(listing.metadata, "entry_points", lambda group: [Broken()])
    found = listing.sections()
    assert found["other (entry point nowhere:entries)"][0][0] == "unavailable"


@pytest.mark.parametrize("code", [
    "import hps_gym.listing as l; l.sections()",
    "import hps_gym.cli as c; c.main(['--version'])",
])
def test_the_library_never_imports_agents_by_name(code) -> None:
    probe = (f"import sys; {code}; "
             "print(sorted(m for m in sys.modules if m.split('.')[0] == 'agents'))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True, cwd="/").stdout.strip().splitlines()[-1]
    assert out == "[]"
