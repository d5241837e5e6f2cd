"""Checking a parsed scenario or sweep file against the schema: one message per problem.

Every message names the key, the value and what is allowed, e.g.
``block.size = -1.0: must be a number > 0 (m)``. Nothing is simulated before a file passes.
"""
from __future__ import annotations

import difflib
import math

from rockfrag.config.schema import BLOCK_KEYS, BY_NAME, KEYS, MAX_BLOCKS, SECTIONS, SHAPE_NAMES, Key, keys_of


class ConfigError(ValueError):
    """A scenario or sweep file with problems; ``problems`` holds one message per problem."""

    def __init__(self, problems: list[str], source: str | None = None):
        self.problems = list(problems)
        self.source = source
        prefix = f"{source}: " if source else ""
        super().__init__("\n".join(prefix + p for p in self.problems))


def show(value) -> str:
    """A value as it would be written in TOML (strings quoted, booleans lower case)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, list):
        return "[" + ", ".join(show(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{...}"
    return repr(value)


def _suggest(word: str, candidates) -> str:
    close = difflib.get_close_matches(word, list(candidates), n=1)
    return f' (did you mean "{close[0]}"?)' if close else ""


def check_value(key: Key, value, where: str | None = None) -> str | None:
    """The problem with one value of ``key`` (``where`` names it, default the dotted key), or None."""
    name = where or key.dotted
    unit = f" ({key.unit})" if key.unit not in ("-", "") else ""
    bad = f"{name} = {show(value)}: must be {key.allowed()}{unit}"
    if key.length is not None:
        if not isinstance(value, list) or len(value) != key.length:
            return bad
        number = Key(key.section, key.name, key.kind, None, key.unit, key.doc, key.range)
        return bad if any(check_value(number, v) for v in value) else None
    if key.kind is bool:
        return None if isinstance(value, bool) else bad
    if key.kind is str:
        if not isinstance(value, str):
            return bad
        return None if key.choices is None or value in key.choices else bad
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return bad
    if key.kind is int and not isinstance(value, int):
        return bad
    if key.range is not None and not key.range.contains(value):
        return bad
    if key.range is None and not math.isfinite(float(value)):
        return bad
    return None


def check_tables(data: dict, *, sweep: bool) -> tuple[dict, list[str]]:
    """Check a parsed TOML document key by key.

    Returns ``(values, problems)``: ``values`` maps dotted keys to the value given (a list of
    values for a swept key in a sweep file), ``problems`` one message per problem. Unknown
    sections and keys, wrong types, values out of range, lists outside sweep files, empty or
    repeated lists, and keys that only belong to the other kind of file are problems.
    """
    values: dict = {}
    problems: list[str] = []
    for section, table in data.items():
        if section == "blocks":
            entries, found = check_blocks(table)
            problems.extend(found)
            values["blocks"] = entries
            continue
        if section not in SECTIONS:
            problems.append(f"[{section}]: unknown section{_suggest(section, SECTIONS)}; "
                            f"allowed: {', '.join(SECTIONS)}")
            continue
        if not isinstance(table, dict):
            problems.append(f"{section} = {show(table)}: must be a table [{section}] of keys")
            continue
        if section == "sweep" and not sweep:
            problems.append(f"[sweep]: only allowed in a sweep file (`rockfrag sweep`), "
                            "not in a scenario for `rockfrag run`")
            continue
        allowed = {k.name: k for k in keys_of(section)}
        for name, value in table.items():
            dotted = f"{section}.{name}"
            key = allowed.get(name)
            if key is None:
                problems.append(f"{dotted} = {show(value)}: unknown key{_suggest(name, allowed)}; "
                                f"[{section}] has {', '.join(allowed)}")
                continue
            if sweep and dotted == "run.seed":
                problems.append(f"run.seed = {show(value)}: not allowed in a sweep file; set "
                                "[sweep] seed, the run seeds derive from it")
                continue
            problems.extend(_check_entry(key, value, sweep))
            values[dotted] = value
    return values, problems


def check_blocks(tables) -> tuple[list[dict], list[str]]:
    """Check the ``[[blocks]]`` tables: ``(entries, problems)``, entries as given (key -> value).

    Each entry is named ``blocks[i]`` (0-based, in file order) in the messages; its lists are
    vectors, never sweeps."""
    allowed = {k.name: k for k in BLOCK_KEYS}
    if not isinstance(tables, list) or not tables or not all(isinstance(t, dict) for t in tables):
        return [], [f"blocks = {show(tables)}: must be an array of tables, one `[[blocks]]` "
                    f"header per block (1 to {MAX_BLOCKS})"]
    problems = []
    if len(tables) > MAX_BLOCKS:
        problems.append(f"blocks: {len(tables)} [[blocks]] tables; at most {MAX_BLOCKS} allowed")
    for i, table in enumerate(tables):
        for name, value in table.items():
            key = allowed.get(name)
            where = f"blocks[{i}].{name}"
            if key is None:
                problems.append(f"{where} = {show(value)}: unknown key{_suggest(name, allowed)}; "
                                f"[[blocks]] has {', '.join(allowed)}")
            elif (problem := check_value(key, value, where)):
                problems.append(problem)
        if "size" in table and "volume" in table:
            problems.append(f"blocks[{i}].volume = {show(table['volume'])}: not allowed together with "
                            f"blocks[{i}].size = {show(table['size'])}; give one of them")
    return [dict(t) for t in tables], problems


def _check_entry(key: Key, value, sweep: bool) -> list[str]:
    """Problems of one entry: a single value or, in a sweep file, a list of values."""
    if not isinstance(value, list) or key.length is not None:
        problem = check_value(key, value)
        return [problem] if problem else []
    if not sweep:
        return [f"{key.dotted} = {show(value)}: must be a single value, {key.allowed()}; lists are "
                "allowed only in sweep files (`rockfrag sweep`)"]
    if not key.sweepable:
        return [f"{key.dotted} = {show(value)}: cannot be swept; must be a single value, {key.allowed()}"]
    if not value:
        return [f"{key.dotted} = []: a swept key needs at least one value, each {key.allowed()}"]
    problems = [p for i, v in enumerate(value) if (p := check_value(key, v, f"{key.dotted}[{i}]"))]
    if not problems and len(set(map(show, value))) != len(value):
        problems.append(f"{key.dotted} = {show(value)}: repeated values; each grid value once "
                        "(use [sweep] repeats for repeats)")
    return problems


def resolve(values: dict) -> dict:
    """Every key with its value (defaults filled, derived geometry computed).

    ``values`` holds single values only. Material and breakage constants left out stay None:
    they come from the material preset when the run is built (``rockfrag.run``).
    """
    out = {k.dotted: values.get(k.dotted, k.default) for k in KEYS if k.section != "sweep"}
    if out["block.volume"] is not None:
        out["block.size"] = volume_size(out["block.volume"])
    d = out["bed.particle_size"]
    blocks = resolve_blocks(out, values.get("blocks"))
    reach = max(b["size"] for b in blocks)
    span_x, span_y = (max(b["offset"][i] for b in blocks) - min(b["offset"][i] for b in blocks) for i in (0, 1))
    in_d, in_block = out["bed.span"]

    def side(spread: float) -> float:
        return derived_side(max(in_d * d, spread + in_block * reach), out["bed.tile_cell"])
    if out["bed.length"] is None:
        out["bed.length"] = side(span_x)
    if out["bed.width"] is None:
        out["bed.width"] = side(span_y) if values.get("blocks") is not None else out["bed.length"]
    if out["bed.count"] is None:
        if out["bed.layer_height"] is None:
            out["bed.layer_height"] = 3.0 * d
        volume = 0.6 * out["bed.length"] * out["bed.width"] * out["bed.layer_height"]
        out["bed.count"] = max(1, math.ceil(volume / (math.pi * d**3 / 6.0)))
    if out["bed.tile_cell"] is not None and out["bed.tile"] is None:
        # the odd count nearest to L / c (ties down): the middle tile, the cell itself, lies under the block
        tile = [2 * max(0, math.ceil((out[k] / out["bed.tile_cell"] - 1.0) / 2.0 - 0.5)) + 1
                for k in ("bed.length", "bed.width")]
        out["bed.tile"] = None if tile == [1, 1] else tile
    return out


def derived_side(side: float, cell: float | None) -> float:
    """A derived box side: ``side`` itself, or with a tiling cell the smallest odd number of cells
    that holds it (1e-9 relative slack, so that 12·0.2 m stays one 2.4 m cell): the cell, the bed
    every block size of a sweep shares, then lies under the block."""
    if cell is None:
        return side
    n = max(1, math.ceil(side / cell * (1.0 - 1e-9)))
    return (n + 1 - n % 2) * cell


def volume_size(volume: float) -> float:
    """The volume-equivalent diameter D = (6V/π)^(1/3) of a volume V (m³ -> m)."""
    return (6.0 * volume / math.pi) ** (1.0 / 3.0)


def resolve_blocks(out: dict, entries: list[dict] | None) -> list[dict]:
    """Every block with every ``[[blocks]]`` key resolved (``out``: the resolved flat keys).

    Without ``entries`` the one block of ``[block]``, centred (offset [0, 0]). A key left out
    of an entry takes ``[block]``'s size/volume and shape, ``drop.height``, or the default of
    the schema; blocks without ``offset`` stand in a row along x, centred on 0, 1.5·D_max apart.
    Each block also gets ``index`` and ``volume`` (π D³/6 when given by size).
    """
    blocks = []
    for i, entry in enumerate(entries if entries is not None else [{}]):
        if "volume" in entry:
            size, volume = volume_size(entry["volume"]), entry["volume"]
        else:
            size = entry.get("size", out["block.size"])
            volume = out["block.volume"] if "size" not in entry and out["block.volume"] is not None \
                else math.pi * size**3 / 6.0
        blocks.append({"index": i, "size": size, "volume": volume,
                       **{k: entry.get(k, out[f"block.{k}"]) for k in SHAPE_NAMES},
                       "offset": entry.get("offset"), "height": entry.get("height", out["drop.height"]),
                       "horizontal_velocity": list(entry.get("horizontal_velocity", [0.0, 0.0])),
                       "angular_velocity": list(entry.get("angular_velocity", [0.0, 0.0, 0.0])),
                       "release_time": entry.get("release_time", 0.0)})
    spacing = 1.5 * max(b["size"] for b in blocks)
    for b in blocks:
        if b["offset"] is None:
            b["offset"] = [(b["index"] - 0.5 * (len(blocks) - 1)) * spacing, 0.0]
        b["offset"] = [float(x) for x in b["offset"]]
    return blocks


def check_combination(values: dict, where: str = "") -> list[str]:
    """Problems between keys of one scenario (``values`` single-valued and individually valid).

    ``where`` is appended to messages (e.g. the grid point of a sweep).
    """
    problems = []
    out = resolve(values)
    if values.get("bed.count") is not None and values.get("bed.layer_height") is not None:
        problems.append(f"bed.layer_height = {show(values['bed.layer_height'])}: not allowed together "
                        f"with bed.count = {show(values['bed.count'])}; give one of them")
    if values.get("block.size") is not None and values.get("block.volume") is not None:
        problems.append(f"block.volume = {show(values['block.volume'])}: not allowed together with "
                        f"block.size = {show(values['block.size'])}; give one of them")
    if values.get("bed.tile") is not None and values.get("bed.tile_cell") is not None:
        problems.append(f"bed.tile_cell = {show(values['bed.tile_cell'])}: not allowed together with "
                        f"bed.tile = {show(values['bed.tile'])}; give one of them")
    block, d = out["block.size"], out["bed.particle_size"]
    if out["bed.tile"] is not None and out["ground.type"] == "bed":
        for name, n in zip(("bed.length", "bed.width"), out["bed.tile"]):
            if out[name] / n < 2.0 * d:
                problems.append(f"bed.tile = {show(out['bed.tile'])}: the cell's {name}/{n} = {out[name] / n:g} m "
                                f"must be >= 2·bed.particle_size = {2.0 * d:g} m; tile less, or give a larger {name}")
    entries = values.get("blocks")
    if out["ground.type"] == "bed" and entries is None:
        for name in ("bed.length", "bed.width"):
            need = max(block, 2.0 * d)
            if out[name] < need:
                problems.append(f"{name} = {show(out[name])}: must be >= {need:g} m, the box must hold "
                                f"the block (block.size = {show(block)}) and two bed rocks "
                                f"(bed.particle_size = {show(d)})")
    elif out["ground.type"] == "bed":
        for b in resolve_blocks(out, entries):
            for axis, name in enumerate(("bed.length", "bed.width")):
                reach = abs(b["offset"][axis]) + 0.5 * b["size"]
                if 2.0 * reach > out[name]:
                    problems.append(f"{name} = {show(out[name])}: must be >= {2.0 * reach:g} m, the box "
                                    f"must hold blocks[{b['index']}] (offset {show(b['offset'])}, size "
                                    f"{b['size']:g} m)")
    if out["material.preset"] != "ore" and out["breakage.enabled"]:
        problems.append(f"material.preset = {show(out['material.preset'])}: has no breakage constants; "
                        'use "ore" or set breakage.enabled = false')
    for b in resolve_blocks(out, entries) if entries is not None else []:
        if b["release_time"] >= out["solver.max_time"]:
            problems.append(f"blocks[{b['index']}].release_time = {show(b['release_time'])}: must be < "
                            f"solver.max_time = {show(out['solver.max_time'])} s")
    if out["output.sample_interval"] > out["solver.max_time"]:
        problems.append(f"output.sample_interval = {show(out['output.sample_interval'])}: must be <= "
                        f"solver.max_time = {show(out['solver.max_time'])} s")
    if out["solver.dt"] is not None and out["solver.dt"] > out["output.sample_interval"]:
        problems.append(f"solver.dt = {show(out['solver.dt'])}: must be <= output.sample_interval = "
                        f"{show(out['output.sample_interval'])} s")
    return [p + where for p in problems]


__all__ = ["ConfigError", "check_tables", "check_blocks", "check_value", "check_combination", "resolve",
           "resolve_blocks", "volume_size", "show", "BY_NAME"]
