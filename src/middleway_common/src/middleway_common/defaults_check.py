"""Checks that the defaults written in a dynamic_reconfigure .cfg or a launch yaml agree with the
core config struct, where the one true default lives.

A package's test gets the core defaults from a small executable of its own (JSON on stdout) and
calls compare(); each disagreement is one line naming the file, the parameter and both values.
"""
import ast
import math

import yaml


def _literal(node):
    try:
        return ast.literal_eval(node)
    except ValueError:
        return None  # an expression (e.g. a constant from the generator); not comparable


def cfg_defaults(path):
    """{name: {"default", "min", "max"}} of every gen.add(...) in a dynamic_reconfigure .cfg."""
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read(), filename=path)
    out = {}
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                and node.func.attr == "add" and node.args):
            continue
        name = _literal(node.args[0])
        if not isinstance(name, str):
            continue
        # gen.add(name, paramtype, level, description, default, min, max, edit_method)
        values = {"default": None, "min": None, "max": None}
        for key, index in (("default", 4), ("min", 5), ("max", 6)):
            if len(node.args) > index:
                values[key] = _literal(node.args[index])
        for kw in node.keywords:
            if kw.arg in values:
                values[kw.arg] = _literal(kw.value)
        out[name] = values
    return out


def yaml_params(path, namespace=None):
    """A yaml's parameters flattened to "a/b" names (under `namespace` if given)."""
    with open(path, encoding="utf-8") as f:
        data = yaml.safe_load(f) or {}
    if namespace:
        for part in namespace.strip("/").split("/"):
            data = data.get(part, {})

    flat = {}

    def walk(prefix, value):
        if isinstance(value, dict):
            for k, v in value.items():
                walk(f"{prefix}/{k}" if prefix else str(k), v)
        else:
            flat[prefix] = value

    walk("", data)
    return flat


def _same(a, b):
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b or a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        if math.isnan(float(a)) and math.isnan(float(b)):
            return True
        return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=1e-12)
    return a == b


def compare(core, declared, where, require_all=True):
    """Lines describing every disagreement between the core defaults and a file's values.

    core: {name: default} from the core struct; declared: {name: value} from cfg_defaults (its
    "default") or yaml_params; require_all: a name in the file that the core does not know is an
    error too (a parameter nobody reads)."""
    problems = []
    for name, value in declared.items():
        if isinstance(value, dict) and "default" in value:
            value = value["default"]
        if name not in core:
            if require_all:
                problems.append(f"{where}: '{name}' is not a parameter of the core config")
            continue
        if value is not None and not _same(core[name], value):
            problems.append(f"{where}: '{name}' = {value!r}, the core default is {core[name]!r}")
    return problems
