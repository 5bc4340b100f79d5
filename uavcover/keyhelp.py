"""The reference of every config key, generated from the structured config's docstrings.

Each dataclass of :mod:`uavcover.config` documents its fields in a numpy-style
``Attributes`` section, ``name : [unit] what it does``. This module reads those sections, so
the key listing of ``uavcover --help`` and the comments ``uavcover --cfg job`` prints after
every key come from the schema itself and cannot drift from it (a test checks every leaf
key has one).
"""

from __future__ import annotations

import dataclasses
import inspect
import re

from omegaconf import DictConfig, OmegaConf

ENTRY = re.compile(r"^(\w+) : (.*)$")
KEY_LINE = re.compile(r"^(?P<indent> *)(?P<key>[A-Za-z_]\w*):(?P<rest>( .*)?)$")


def attribute_docs(cls: type) -> dict[str, str]:
    """The ``Attributes`` section of a class's docstring as {field: one-line text}.

    Parameters
    ----------
    cls : a class whose docstring has ``Attributes`` / ``----------`` and entries
        ``name : text``, continued on lines indented under it.

    Returns
    -------
    Each entry's text with its continuation lines joined by single spaces; {} without the
    section.
    """
    doc = inspect.cleandoc(cls.__doc__ or "")
    lines = doc.splitlines()
    try:
        start = lines.index("Attributes") + 2
    except ValueError:
        return {}
    docs: dict[str, str] = {}
    name = None
    for line in lines[start:]:
        if not line.strip():
            break
        match = ENTRY.match(line)
        if match:
            name = match.group(1)
            docs[name] = match.group(2).strip()
        elif name is not None and line.startswith(" "):
            docs[name] += " " + line.strip()
    return docs


def key_docs(schema: type | None = None) -> dict[str, str]:
    """Every leaf key of the schema (dotted: ``vehicle.speed_m_s``) with its text, in the
    schema's order; a key its class does not document maps to ''.

    Parameters
    ----------
    schema : the root dataclass; default ``config.UavcoverConf``.
    """
    if schema is None:
        from .config import UavcoverConf

        schema = UavcoverConf
    out: dict[str, str] = {}

    def walk(cls: type, prefix: str) -> None:
        docs = attribute_docs(cls)
        instance = cls()
        for f in dataclasses.fields(cls):
            value = getattr(instance, f.name)
            if dataclasses.is_dataclass(value):
                walk(type(value), f"{prefix}{f.name}.")
            else:
                out[f"{prefix}{f.name}"] = docs.get(f.name, "")

    walk(schema, "")
    return out


def annotate_yaml(text: str, docs: dict[str, str] | None = None, package: str = "") -> str:
    """YAML as ``OmegaConf.to_yaml`` writes it, each documented key's line followed by its
    text as a comment (``speed_m_s: 14.2405  # [m/s] constant airspeed ...``). Still YAML.

    Parameters
    ----------
    text : block-style YAML of (part of) the config; a leading ``# @package x`` line (Hydra's
        ``--package``) puts its keys under ``x``.
    docs : {dotted key: text}; default :func:`key_docs`.
    package : the dotted path ``text``'s top level sits at ('' for the root).
    """
    docs = key_docs() if docs is None else docs
    stack: list[tuple[int, str]] = []  # (indent, key) of the open mappings
    out = []
    for line in text.splitlines():
        found = re.match(r"^# @package (\S+)$", line)
        if found:
            package = found.group(1)
            out.append(line)
            continue
        match = KEY_LINE.match(line)
        if not match:
            out.append(line)
            continue
        indent = len(match.group("indent"))
        while stack and stack[-1][0] >= indent:
            stack.pop()
        parts = ([package] if package else []) + [k for _, k in stack] + [match.group("key")]
        key = ".".join(parts)
        stack.append((indent, match.group("key")))
        note = docs.get(key)
        out.append(f"{line}  # {note}" if note else line)
    return "\n".join(out) + ("\n" if text.endswith("\n") else "")


def help_listing(root: DictConfig) -> str:
    """The composed config without ``hydra``, annotated (:func:`annotate_yaml`), for the help
    template (``${uavcover_keys:}``); ``$`` doubled for Hydra's ``string.Template``."""
    keys = [k for k in root.keys() if k != "hydra"]
    text = OmegaConf.to_yaml(OmegaConf.masked_copy(root, keys))
    return annotate_yaml(text).replace("$", "$$")


def register_resolver() -> None:
    """Register ``${uavcover_keys:}`` (the annotated listing of every key) for conf/hydra/help."""
    if not OmegaConf.has_resolver("uavcover_keys"):
        OmegaConf.register_new_resolver(
            "uavcover_keys", lambda *, _root_: help_listing(_root_), use_cache=False
        )


def _value_text(value) -> str:
    """A composed value as the command line would take it (null, true, lists as [...])."""
    if OmegaConf.is_list(value) or isinstance(value, (list, tuple)):
        return "[" + ", ".join(_value_text(v) for v in value) + "]"
    return OmegaConf.to_yaml({"v": value}).strip()[3:].strip()


PIPE = "\\|"
"""A ``|`` inside a markdown table cell."""


def markdown_table(cfg: DictConfig) -> str:
    """README's table of every key: its default (``cfg``: the composed default config) and
    its unit and meaning (:func:`key_docs`). ``python -m uavcover.keyhelp`` prints it."""
    rows = ["| key | default | unit and meaning |", "|---|---|---|"]
    for key, note in key_docs().items():
        value = _value_text(OmegaConf.select(cfg, key)).replace("|", PIPE)
        rows.append(f"| `{key}` | `{value}` | {note.replace('|', PIPE)} |")
    return "\n".join(rows) + "\n"


def _default_config() -> DictConfig:
    """conf/ composed with no overrides, as ``uavcover --cfg job`` shows it."""
    from hydra import compose, initialize_config_dir

    from .config import CONF_DIR, register_configs

    register_configs()
    with initialize_config_dir(config_dir=CONF_DIR, version_base=None):
        return compose(config_name="config")


if __name__ == "__main__":
    print(markdown_table(_default_config()), end="")
