"""Vessel models as data (TOML files in `data/`) and the registry that lists them."""

from .registry import get_vessel, list_vessels, load_vessel_toml, register_vessel, vessel_from_dict

__all__ = ["get_vessel", "list_vessels", "load_vessel_toml", "register_vessel", "vessel_from_dict"]
