"""Reading scenarios: the only place YAML is read (``yaml.safe_load`` only)."""

from __future__ import annotations

from pathlib import Path

import yaml
from pydantic import ValidationError

from seadeploy.scenario.errors import ScenarioError, from_validation_error
from seadeploy.scenario.schema import SCENARIO, Scene

__all__ = ["load_scenario", "parse_scenario", "read_yaml_value", "ScenarioError"]


def read_yaml_value(text: str):
    """One value written as YAML (a command line's ``--set PATH=VALUE``); raises ``yaml.YAMLError``."""
    return yaml.safe_load(text)


def _not_unicode(data, path: str = "") -> str | None:
    """The path of the first key or string that is not Unicode text (a lone surrogate, as a YAML
    ``"\\ud800"`` escape gives), or None. pydantic cannot even report such a value."""
    if isinstance(data, str):
        try:
            data.encode("utf-8")
        except UnicodeEncodeError:
            return path or "(top level)"
    elif isinstance(data, dict):
        for k, v in data.items():
            where = f"{path}.{k}" if path else str(k)
            found = _not_unicode(k, where) or _not_unicode(v, where)
            if found:
                return found
    elif isinstance(data, list):
        for i, v in enumerate(data):
            found = _not_unicode(v, f"{path}[{i}]")
            if found:
                return found
    return None


def parse_scenario(data, *, file: str | None = None, check: bool = True):
    """Validate a mapping (already parsed YAML) into a scene; raises :class:`ScenarioError`."""
    if not isinstance(data, dict):
        raise ScenarioError(f"a scenario is a mapping of keys, got {type(data).__name__}", file=file)
    if "scene" not in data:
        raise ScenarioError("required field is missing; allowed: mission, inflation", file=file, field="scene")
    bad = _not_unicode(data)
    if bad:
        raise ScenarioError("not Unicode text (a lone surrogate such as \\ud800); write the character "
                            "itself", file=file, field=bad)
    try:
        scene = SCENARIO.validate_python(data)
    except ValidationError as err:
        raise from_validation_error(err, Scene, file=file) from None
    if check:
        from seadeploy.scenario.checks import check_scene

        try:
            check_scene(scene)
        except ScenarioError as err:
            raise err.with_file(file) if file else err from None
    return scene


def load_scenario(path, *, check: bool = True):
    """Read and validate a scenario file; raises :class:`ScenarioError` naming the file and field."""
    p = Path(path)
    name = str(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError("file not found", file=name) from None
    except (OSError, UnicodeDecodeError) as err:
        raise ScenarioError(f"cannot read file: {err}", file=name) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
        problem = getattr(err, "problem", None) or str(err)
        raise ScenarioError(f"malformed YAML: {where}{problem}", file=name) from None
    return parse_scenario(data, file=name, check=check)
