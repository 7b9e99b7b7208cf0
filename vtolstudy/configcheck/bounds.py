"""Bounded input (issue 22, item 2): the config is refused, in one line, before anything walks it
when it is too large, when its YAML aliases would expand beyond a budget, when a string or a key
is longer than any note needs, when an integer is outside what its consumer supports, or when a
key carries leading or trailing white space (shown in quotes, with the key it was meant to be).

Pure functions on YAML text, composed YAML nodes and plain dicts; no file is opened here.
"""
from __future__ import annotations

from typing import Any, Iterable, Mapping

from vtolstudy.configcheck.units import ConfigError

#: largest config file accepted (bytes); config/config.yaml is about 20 kB
MAX_CONFIG_BYTES = 1_000_000
#: largest number of YAML nodes after expanding every alias (config/config.yaml has ~2,500):
#: a "billion laughs" alias bomb (9 aliases x 9 levels = 9**9 nodes) is refused before it is walked
MAX_EXPANDED_NODES = 200_000
#: longest string (a note, a reference) or key accepted, in characters; the longest note of
#: config/config.yaml has ~300. A 10 MB note would be copied into every artifact and the report.
MAX_STRING = 4000
#: seeds feed numpy (SeedSequence / RandomState: any non-negative int, but RandomState < 2**32)
#: and are written as netCDF attributes (int64 at most): the range both accept is [0, 2**32 - 1]
SEED_MAX = 2**32 - 1
#: any other integer must be exact as a double (JSON, netCDF float attributes): |n| <= 2**53
INT_MAX = 2**53


def check_text_size(text: str, source: str) -> None:
    """Refuse a config text larger than :data:`MAX_CONFIG_BYTES` (before YAML parses it)."""
    n = len(text.encode("utf-8", "surrogatepass"))
    if n > MAX_CONFIG_BYTES:
        raise ConfigError(f"{source}: {n:,} bytes is too large for a config file (at most "
                          f"{MAX_CONFIG_BYTES:,}; put data in data/ and name it by path)")


def expanded_size(node, budget: int = MAX_EXPANDED_NODES) -> int:
    """Number of nodes of a composed YAML node graph once every alias is expanded.

    An alias is the same node object reached twice, so the count is memoised by node id: cost
    linear in the number of distinct nodes however deep the aliases nest.  Counting stops (and
    returns a number > ``budget``) as soon as the budget is exceeded.
    """
    memo: dict[int, int] = {}

    def size(n) -> int:
        k = id(n)
        if k in memo:
            return memo[k]
        memo[k] = budget + 1          # a cycle (a recursive alias) counts as over budget
        total = 1
        value = getattr(n, "value", None)
        if isinstance(value, list):
            for item in value:
                for child in (item if isinstance(item, tuple) else (item,)):
                    total += size(child)
                    if total > budget:
                        memo[k] = total
                        return total
        memo[k] = total
        return total

    return size(node)


def check_alias_budget(node, source: str) -> None:
    """Refuse a YAML document whose aliases expand beyond :data:`MAX_EXPANDED_NODES` nodes."""
    if node is not None and expanded_size(node) > MAX_EXPANDED_NODES:
        raise ConfigError(f"{source}: the YAML aliases (*name) expand to more than {MAX_EXPANDED_NODES:,} "
                          f"nodes (an alias bomb?); write the values out or use fewer nested aliases")


def _walk(node, path=()):
    yield path, node
    if isinstance(node, Mapping):
        for k, v in node.items():
            yield from _walk(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _walk(v, (*path, i))


def _key(path: Iterable) -> str:
    return ".".join(str(p) for p in path) or "(top level)"


def check_keys_and_strings(config: Mapping) -> None:
    """Keys: strings without leading/trailing white space; every string <= :data:`MAX_STRING`."""
    for path, node in _walk(config):
        if isinstance(node, Mapping):
            for k in node:
                if isinstance(k, str) and k != k.strip():
                    where = _key(path)
                    kind = ("leading and trailing" if k != k.lstrip() and k != k.rstrip()
                            else "leading" if k != k.lstrip() else "trailing")
                    raise ConfigError(f"config {where}: the key {k!r} has {kind} white space (between the "
                                      f"quotes); did you mean '{k.strip()}'?")
                if isinstance(k, str) and len(k) > MAX_STRING:
                    raise ConfigError(f"config {_key(path)}: a key of {len(k):,} characters (at most {MAX_STRING:,})")
        elif isinstance(node, str) and len(node) > MAX_STRING:
            raise ConfigError(f"config {_key(path)}: a string of {len(node):,} characters is too long "
                              f"(at most {MAX_STRING:,}; a note or reference needs far less)")


def check_integers(config: Mapping) -> None:
    """Seeds in [0, :data:`SEED_MAX`]; every other integer within +-:data:`INT_MAX`."""
    for path, node in _walk(config):
        if not isinstance(node, int) or isinstance(node, bool) or not path:
            continue
        name = str(path[-1])
        if name.endswith("seed"):
            if not 0 <= node <= SEED_MAX:
                raise ConfigError(f"config {_key(path)}: {node} is out of range for a seed (numpy and the "
                                  f"netCDF attribute take 0 .. {SEED_MAX} = 2**32 - 1)")
        elif abs(node) > INT_MAX:
            raise ConfigError(f"config {_key(path)}: {node} is too large (an integer must be within "
                              f"+-2**53 = {INT_MAX}, exact as a double)")


def check_bounded(config: Any) -> None:
    """Every bounded-input check of a parsed config (keys, strings, integers)."""
    if isinstance(config, Mapping):
        check_keys_and_strings(config)
        check_integers(config)


# ---------------------------------------------------------------- config as code (issue 22, item 6)
#: the environment variable that opts in to YTE templating (documented in README.md, "Config as code")
YTE_OPT_IN = "VTOLSTUDY_ALLOW_YTE"


def check_no_yte(data: Any, source: str, opted_in: bool = False) -> None:
    """Refuse a config that asks for YTE templating (``__use_yte__: true`` at its top level): its
    ``?``-prefixed keys and values are Python, run while Snakemake reads the file. Allowed only
    with the documented opt-in (``opted_in``: the caller reads ``VTOLSTUDY_ALLOW_YTE=1``)."""
    if isinstance(data, Mapping) and data.get("__use_yte__") and not opted_in:
        raise ConfigError(f"{source}: __use_yte__ makes this config file a YTE template whose ?-entries run "
                          f"Python; refused (a config is data). Write plain values, or opt in for a file you "
                          f"trust with {YTE_OPT_IN}=1 (README.md, 'Config as code')")
