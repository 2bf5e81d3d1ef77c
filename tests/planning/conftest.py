"""Fixtures for the planning tests: the channel scenario and its bank / moored-vessel outline points."""

from __future__ import annotations

import numpy as np
import pytest
from planning_helpers import ChannelScenario, default_channel


@pytest.fixture(scope="session")
def channel() -> ChannelScenario:
    return default_channel()


@pytest.fixture(scope="session")
def boundary_points(channel: ChannelScenario) -> np.ndarray:
    return channel.boundary_points(0.5)
