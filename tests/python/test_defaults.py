"""Every Python default of matching and groupwise landmarking is the Rust core's (issue 13).

``medialmark._core.DEFAULTS`` is built from the ``Default`` impls of the core's ``*Params``; the
binding signatures, ``medialmark.match`` / ``medialmark.landmark`` and the stubs must agree with it.
"""

from __future__ import annotations

import ast
import inspect
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import medialmark as mm
from medialmark import _core

DEFAULTS = _core.DEFAULTS

# ``landmark`` takes None for these and resolves them (``gamma``: or ``n_landmarks``;
# ``block_size``: 256 with an executor); checked by a run below.
RESOLVED_LATER = {"gamma", "block_size"}


def same(a: object, b: object) -> bool:
    """Equal and of the same type (so that True is not 1 and 4 is not 4.0)."""
    return type(a) is type(b) and a == b


def keyword_defaults(f: Callable[..., Any]) -> dict[str, Any]:
    return {
        name: p.default
        for name, p in inspect.signature(f).parameters.items()
        if p.kind is inspect.Parameter.KEYWORD_ONLY and p.default is not inspect.Parameter.empty
    }


def hands() -> tuple[mm.Shape, mm.Shape]:
    a, b = _core.synthetic_hands(2, 0)
    return mm.Shape.from_points(a), mm.Shape.from_points(b)


def test_defaults_are_read_only_and_cover_both_bindings() -> None:
    with pytest.raises(TypeError):
        DEFAULTS["dummy_cost"] = 1.0  # type: ignore[index]
    names = set(keyword_defaults(_core.match_shapes)) | set(keyword_defaults(_core.GroupwiseConfig))
    assert names == set(DEFAULTS)


@pytest.mark.parametrize(
    "binding", [_core.match_shapes, _core.GroupwiseConfig, _core.shape_context]
)
def test_binding_signatures_show_the_core_defaults(binding: Callable[..., Any]) -> None:
    shown = keyword_defaults(binding)
    assert shown
    for name, default in shown.items():
        # A default computed from the core shows as `...` in a native signature.
        if default is not Ellipsis:
            assert same(default, DEFAULTS[name]), name


def test_binding_defaults_are_the_core_defaults() -> None:
    # The keyword arguments a binding object keeps for pickling are the ones it ran with.
    config = _core.GroupwiseConfig().__reduce__()[0].keywords
    assert set(config) == set(keyword_defaults(_core.GroupwiseConfig))
    for name, value in config.items():
        assert same(value, DEFAULTS[name]), name
    recipe = _core.match_shapes(*hands()).__reduce__()[0].keywords
    assert set(recipe) == set(keyword_defaults(_core.match_shapes))
    for name, value in recipe.items():
        assert same(value, DEFAULTS[name]), name


@pytest.mark.parametrize("f", [mm.match, mm.landmark])
def test_api_defaults_are_the_core_defaults(f: Callable[..., Any]) -> None:
    defaults = keyword_defaults(f)
    checked = 0
    for name, default in defaults.items():
        if name not in DEFAULTS:
            continue  # a Python-side option (strict, executor, progress, ...)
        checked += 1
        if f is mm.landmark and name in RESOLVED_LATER:
            assert default is None, name
        else:
            assert same(default, DEFAULTS[name]), name
    assert checked >= 15


def test_landmark_resolves_gamma_to_the_core_default() -> None:
    lm = mm.landmark(list(hands()))
    assert same(lm.gamma, DEFAULTS["gamma"])
    direct = mm.landmark(list(hands()), gamma=DEFAULTS["gamma"], block_size=DEFAULTS["block_size"])
    np.testing.assert_array_equal(lm.points, direct.points)


def _stub_defaults() -> dict[str, dict[str, Any]]:
    tree = ast.parse(Path(mm.__file__).with_name("_core.pyi").read_text(encoding="utf-8"))
    found: dict[str, dict[str, Any]] = {}

    def collect(key: str, fn: ast.FunctionDef) -> None:
        args = fn.args
        found[key] = {
            a.arg: ast.literal_eval(d)
            for a, d in zip(args.kwonlyargs, args.kw_defaults)
            if d is not None
        }

    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and node.name in ("match_shapes", "shape_context"):
            collect(node.name, node)
        if isinstance(node, ast.ClassDef) and node.name == "GroupwiseConfig":
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and item.name == "__new__":
                    collect("GroupwiseConfig", item)
    return found


def test_stub_defaults_are_the_core_defaults() -> None:
    # The stubs write `...` where the runtime default is computed from the core (stubtest wants
    # the runtime's `...`); any literal default they do write must be the core's.
    found = _stub_defaults()
    assert set(found) == {"match_shapes", "shape_context", "GroupwiseConfig"}
    for key, defaults in found.items():
        assert set(defaults) <= set(DEFAULTS), key
        for name, default in defaults.items():
            if default is not Ellipsis:
                assert same(default, DEFAULTS[name]), f"{key}({name}=...)"
    assert set(found["GroupwiseConfig"]) == set(keyword_defaults(_core.GroupwiseConfig))
    assert set(found["match_shapes"]) == set(keyword_defaults(_core.match_shapes))
