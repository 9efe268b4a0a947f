"""Dotted paths into a scenario mapping: parse, read, write, check against the schema.

A path names one scenario field the way the error messages do:
``ocean.current.reference_speed_mps``, ``plan.spacing_m``,
``path.waypoints_m[1][0]``. Fields with defaults may be absent from the YAML,
so paths are resolved against the *full* mapping of the validated scene
(``scene.model_dump(mode="json")``, every default filled in), which
:func:`full_mapping` builds; re-validating that mapping gives the same scene.
"""

from __future__ import annotations

import copy
import difflib
import re
from typing import Annotated, get_args, get_origin

import yaml

from seadeploy.scenario.errors import ScenarioError, _is_model, _union_members, _unwrap

__all__ = ["parse_path", "format_path", "full_mapping", "get_path", "set_path", "check_path",
           "check_value_kind", "parse_set", "apply_sets", "selects_variant"]

_NAME = r"[A-Za-z_][A-Za-z0-9_]*"
_FULL = re.compile(rf"{_NAME}(?:\.{_NAME}|\[\d+\])*")
_STEP = re.compile(rf"({_NAME})|\[(\d+)\]")
_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+")


def parse_path(text: str) -> tuple[str | int, ...]:
    """``"a.b[1][0]"`` -> ``("a", "b", 1, 0)``; raises :class:`ScenarioError` on bad syntax."""
    text = text.strip()
    if not _FULL.fullmatch(text):
        raise ScenarioError(f"malformed scenario path '{text}' (expected e.g. plan.spacing_m or "
                            "path.waypoints_m[1][0])", field=text or None)
    return tuple(m.group(1) if m.group(1) else int(m.group(2)) for m in _STEP.finditer(text))


def format_path(steps) -> str:
    out = ""
    for s in steps:
        out += f"[{s}]" if isinstance(s, int) else (f".{s}" if out else s)
    return out


def full_mapping(scene) -> dict:
    """The scene as a plain mapping with every default filled in (JSON types)."""
    return scene.model_dump(mode="json")


def _walk(data, steps, text):
    node = data
    for i, step in enumerate(steps):
        here = format_path(steps[:i]) or "the scenario"
        if isinstance(step, int):
            if not isinstance(node, list):
                raise ScenarioError(f"unknown scenario path '{text}': {here} is not a list", field=text)
            if not step < len(node):
                raise ScenarioError(f"unknown scenario path '{text}': {here} has {len(node)} entries "
                                    f"(index {step} is out of range)", field=text)
        else:
            if not isinstance(node, dict):
                raise ScenarioError(f"unknown scenario path '{text}': {here} has no fields", field=text)
            if step not in node:
                keys = sorted(node)
                close = difflib.get_close_matches(step, keys, n=1)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise ScenarioError(f"unknown scenario path '{text}': no field '{step}' in {here}{hint}; "
                                    f"fields there: {', '.join(keys)}", field=text)
        node = node[step]
    return node


def check_path(data: dict, text: str) -> tuple[str | int, ...]:
    """Parse ``text`` and check it names a leaf field of the full mapping ``data``."""
    steps = parse_path(text)
    value = _walk(data, steps, text)
    if isinstance(value, dict):
        raise ScenarioError(f"scenario path '{text}' is a section, not a value; its fields: "
                            f"{', '.join(sorted(value))}", field=text)
    return steps


def get_path(data: dict, steps):
    return _walk(data, steps, format_path(steps))


def set_path(data: dict, steps, value) -> dict:
    """A deep copy of ``data`` with the field at ``steps`` set to ``value``.

    An integral float written over an int field becomes an int (so grids and
    draws can address counts). A new value of the field that chooses a
    section's variant (:func:`selects_variant`: ``fidelity.inflation.model=lumped``,
    ``plan.kind=uicsa``) starts its section afresh, from the new variant's
    defaults: the old variant's fields do not belong to it.
    """
    out = copy.deepcopy(data)
    parent = _walk(out, steps[:-1], format_path(steps))
    old = _walk(out, steps, format_path(steps))
    if isinstance(old, int) and not isinstance(old, bool) and isinstance(value, float) and value.is_integer():
        value = int(value)
    if value != old and selects_variant(data, steps):
        parent.clear()
    parent[steps[-1]] = value
    return out


def _models(tp) -> list:
    """The models a field's type allows (one, or a union's members)."""
    tp = _unwrap(tp)
    return [m for m in (_union_members(tp) or [tp]) if _is_model(m)]


def _member(tp, node, disc):
    """The model that the mapping ``node`` of a field typed ``tp`` is: the field's one model, or
    the union member whose discriminator ``disc`` takes ``node``'s value."""
    ms = _models(tp)
    if len(ms) == 1:
        return ms[0]
    if disc is None or not isinstance(node, dict):
        return None
    return next((m for m in ms if disc in m.model_fields
                 and node.get(disc) in get_args(m.model_fields[disc].annotation)), None)


def _discriminator(tp, field=None) -> str | None:
    """The pydantic discriminator of a union of models: on the field's ``FieldInfo`` (where
    pydantic puts an ``Annotated`` alias's ``Field(discriminator=...)``), or inside the type."""
    d = getattr(field, "discriminator", None)
    while d is None and tp is not None:
        if get_origin(tp) is Annotated:
            d = next((a.discriminator for a in get_args(tp)[1:] if getattr(a, "discriminator", None)),
                     None)
            tp = get_args(tp)[0]
        elif len(_union_members(tp)) == 1:  # Optional[...]
            tp = _union_members(tp)[0]
        else:
            break
    return d if isinstance(d, str) else None


def selects_variant(data: dict, steps) -> bool:
    """Whether the field at ``steps`` of the full mapping ``data`` chooses its section's variant:
    the section is a union of models and the field is its pydantic discriminator (an inflation
    tier's ``model``, a plan's or a current profile's ``kind``). A soil's ``kind`` is a field of
    one model, and a current's ``direction_deg`` or ``uncertainty_model`` a field that every
    profile has but none is told apart by: values, not choices between models."""
    from seadeploy.scenario.schema import Scene

    tp, node, disc = Scene, data, _discriminator(Scene)
    for step in steps[:-1]:
        if isinstance(step, int):
            args = get_args(_unwrap(tp))
            tp, node = (args[0] if args else None), node[step]
            disc = _discriminator(tp)
            continue
        m = _member(tp, node, disc)
        if m is None or step not in m.model_fields:
            return False
        f = m.model_fields[step]
        tp, node, disc = f.annotation, node[step], _discriminator(f.annotation, f)
    return disc is not None and steps[-1] == disc and len(_models(tp)) > 1


def check_value_kind(data: dict, steps, value, flag: str) -> None:
    """A number field takes only a number (the schema would read ``"8e-3"`` or ``true`` as one)."""
    old = get_path(data, steps)
    if isinstance(old, (int, float)) and not isinstance(old, bool) and not (
            isinstance(value, (int, float)) and not isinstance(value, bool)):
        path = format_path(steps)
        raise ScenarioError(f"{flag} {path}: the field is a number, got {value!r}", field=path)


def parse_set(text: str) -> tuple[str, object]:
    """``"PATH=VALUE"`` -> ``(PATH, value)``, the value read as YAML: ``8e-3``, ``membrane``,
    ``[gravity, drag]``, ``true``."""
    path, sep, raw = text.partition("=")
    if not sep or not path.strip() or not raw.strip():
        raise ScenarioError(f"--set expects PATH=VALUE (e.g. fidelity.inflation.element_size_m=8e-3), "
                            f"got '{text}'", field="--set")
    from seadeploy.scenario.load import read_yaml_value

    try:
        value = read_yaml_value(raw)
    except yaml.YAMLError:
        raise ScenarioError(f"--set {path.strip()}: cannot read the value '{raw}' (YAML)",
                            field=path.strip()) from None
    if isinstance(value, str) and _NUMBER.fullmatch(value.strip()):
        value = float(value)  # YAML 1.1 reads 8e-3 (no dot) as a string
    return path.strip(), value


def apply_sets(scene, sets, *, file: str | None = None):
    """``scene`` with each ``PATH=VALUE`` of ``sets`` (in order) written into its full mapping, then
    validated as a whole (so fields that depend on each other can be set together). Returns
    ``(scene, {path: value})``; raises :class:`ScenarioError` naming the file and the field."""
    if not sets:
        return scene, {}
    from seadeploy.scenario.load import parse_scenario

    data = full_mapping(scene)
    done: dict = {}
    for text in sets:
        try:
            path, value = parse_set(text)
            steps = check_path(data, path)
            check_value_kind(data, steps, value, "--set")
        except ScenarioError as e:
            raise e.with_file(file) if file else e from None
        variant = selects_variant(data, steps)
        data = set_path(data, steps, value)
        done[format_path(steps)] = get_path(data, steps)
        if variant:  # a new variant's section: its defaults, for the sets after it
            data = full_mapping(_parse(parse_scenario, data, file, done, check=False))
    return _parse(parse_scenario, data, file, done), done


def _parse(parse_scenario, data, file, done, check=True):
    try:
        return parse_scenario(data, file=file, check=check)
    except ScenarioError as e:
        sets_text = ", ".join(f"{k}={v!r}" for k, v in done.items())
        raise ScenarioError(f"{e.message} (after --set {sets_text})", file=file, field=e.field) from None
