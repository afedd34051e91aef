"""The wheel's build hook: the repository's facts.toml into the standard wheel as dualarm/facts.toml, never into an editable one."""

from hatchling.builders.hooks.plugin.interface import BuildHookInterface


class FactsHook(BuildHookInterface):
    PLUGIN_NAME = "custom"

    def initialize(self, version: str, build_data: dict) -> None:
        if self.target_name == "wheel" and version == "standard":
            build_data["force_include"]["facts.toml"] = "dualarm/facts.toml"
