"""Issue 12, item 7: a command that explains itself.

Every leaf key of the composed config has a unit or a one-line meaning in the schema's
docstrings, appears in the README's key table (which is generated from them), in
``uavcover --help`` and as a comment in ``uavcover --cfg job``.
"""

import re

import pytest
import yaml
from conftest import REPO, compose_config, run_cli
from omegaconf import OmegaConf

from uavcover.keyhelp import annotate_yaml, attribute_docs, key_docs, markdown_table

README = (REPO / "README.md").read_text()
UNIT = re.compile(r"^\[[^\]]+\] \S")


def leaf_keys(node, prefix=""):
    for key, value in node.items():
        if isinstance(value, dict):
            yield from leaf_keys(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}"


@pytest.fixture(scope="module")
def composed():
    return compose_config([])


@pytest.fixture(scope="module")
def keys(composed):
    return list(leaf_keys(OmegaConf.to_container(composed)))


def test_every_leaf_key_has_a_unit_and_meaning(keys):
    docs = key_docs()
    assert keys == list(docs)  # the schema's keys, in the order --cfg job prints them
    missing = [k for k in keys if not UNIT.match(docs[k])]
    assert not missing, f"no '[unit] meaning' in the config docstrings for {missing}"
    for key in ("cost.flat_cost", "planner.energy_margin", "optimizer_grid_points"):
        assert UNIT.match(docs[key]), key  # the keys without a unit


def test_every_leaf_key_is_in_the_readme(keys):
    absent = [k for k in keys if f"`{k}`" not in README]
    assert not absent, absent
    for key in ("planner.sweep_angle_deg", "mission.max_steps", "battery.capacity_mah"):
        assert f"`{key}`" in README
    assert "endurance" in README


def test_the_readme_key_table_is_the_schema(composed):
    """README's table is `python -m uavcover.keyhelp`: regenerate it when a docstring changes."""
    assert markdown_table(composed) in README


def test_the_readme_names_the_fig10_override():
    assert "`uavcover turn_rates.bound_rad_s=0.3142` is Fig. 10's" in README.replace("**", "")


def test_attributes_are_parsed_with_their_continuation_lines():
    class Doc:
        """Title.

        Attributes
        ----------
        a : [m] one
            and two.
        b : [-] three.

        Notes
        -----
        c : not an attribute.
        """

    assert attribute_docs(Doc) == {"a": "[m] one and two.", "b": "[-] three."}


def test_annotated_yaml_is_still_the_same_yaml(composed):
    plain = OmegaConf.to_yaml(composed)
    annotated = annotate_yaml(plain)
    assert yaml.safe_load(annotated) == yaml.safe_load(plain)
    assert "  speed_m_s: 14.2405  # [m/s]" in annotated
    under = annotate_yaml("# @package vehicle\nspeed_m_s: 14.2405\n")
    assert "speed_m_s: 14.2405  # [m/s]" in under


def test_cfg_job_shows_every_key_with_its_unit(tmp_path, keys):
    proc = run_cli(["--cfg", "job"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    leaf_lines = [ln for ln in lines if re.match(r"^ *\w+:( .*)?$", ln.split("  #")[0])]
    commented = [ln for ln in leaf_lines if "  # [" in ln]
    nodes = {k.rsplit(".", 1)[0] for k in keys if "." in k}
    nodes |= {n.rsplit(".", 1)[0] for n in nodes if "." in n}  # mission.entry -> mission
    assert len(commented) == len(keys)
    assert len(leaf_lines) == len(keys) + len(nodes)  # the other key lines open a group
    assert yaml.safe_load(proc.stdout)["turn_rates"]["kind"] == "range"
    assert list(tmp_path.iterdir()) == []


def test_help_describes_groups_examples_and_keys(tmp_path, keys):
    proc = run_cli(["--help"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    text = proc.stdout
    assert text.startswith("uavcover: plan and fly one coverage mission")
    assert "planner: boustrophedon, rhc, spiral" in text
    assert "sim: kinematic, sixdof" in text
    examples = [
        "uavcover turn_rates.bound_rad_s=0.3142",
        "uavcover region=de_rye_strip planner=boustrophedon",
        "uavcover -m experiment=fig12",
        "uavcover region=my_field.geojson",
        "uavcover --cfg job",
    ]
    for example in examples:
        assert example in text, example
    assert "  flat_cost: 1000.0  # [1/m^2]" in text
    assert text.count("  # [") == len(keys)
    assert "Powered by Hydra" not in text
