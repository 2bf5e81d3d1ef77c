"""`asvsim.datasets.scenarios.scenario_world`: dataset specs resolved through the one scenario loader."""

from __future__ import annotations

import numpy as np
import pytest

from asvsim.datasets.scenarios import scenario_world
from asvsim.sim import load_scenario
from asvsim.world.pcg import generate_port


def test_bundled_scenario_is_the_scenario_loaders_world_with_start_to_goal_path():
    sw = scenario_world("port")
    sc = load_scenario("port")
    assert sw.scene.geometry_hash() == sc.scene.geometry_hash()
    np.testing.assert_array_equal(sw.path_n, [[0.0, 0.0], [1000.0, 0.0]])  # port.toml: pose [0, 0, 0], goal


def test_pcg_world_file_sails_its_centre_line_like_a_pcg_spec():
    """A `[world.pcg]` scenario file gives its channel centre line (it used to give no path at all)."""
    sw = scenario_world("pcg_port")
    port = load_scenario("pcg_port").port
    assert port is not None
    np.testing.assert_array_equal(sw.path_n, port.centre_n)
    spec = scenario_world("pcg:3:4")
    np.testing.assert_array_equal(spec.path_n, generate_port(segments=4, seed=3).centre_n)


def test_scenario_without_start_pose_or_goal_has_no_path():
    assert scenario_world("lake").path_n is None  # lake.toml: a pose, no goal


def test_bad_specs_name_themselves(tmp_path):
    with pytest.raises(ValueError, match="'atlantis': unknown"):
        scenario_world("atlantis")
    with pytest.raises(ValueError, match="pcg:SEED"):
        scenario_world("pcg:x")
    bad = tmp_path / "novessel.toml"
    bad.write_text('[world]\nwater = { box = [0.0, 0.0, 100.0, 100.0, 0.0] }\n')
    with pytest.raises(ValueError, match="vessels"):
        scenario_world(str(bad))
