"""`asvsim.client` keeps the module layout of ASVSim's `cosysairsim` package, so module-level imports map 1:1."""

from __future__ import annotations

import importlib

import pytest

import asvsim.client as airsim


@pytest.mark.parametrize(("module", "names"), [
    ("client", ["VehicleClient", "VesselClient"]),
    ("types", ["Pose", "Quaternionr", "Vector3r", "VesselControls", "DisturbanceControls", "ImageRequest"]),
    ("utils", ["to_quaternion", "to_eularian_angles", "write_png"]),
])
def test_modules_mirror_the_original_package(module: str, names: list[str]):
    mod = importlib.import_module(f"asvsim.client.{module}")
    for name in names:
        assert getattr(mod, name) is getattr(airsim, name)
