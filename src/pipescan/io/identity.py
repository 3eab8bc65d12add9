"""A plan's identity: the hash of its resolved config, the pipescan version, and the plan id.

The config hash is the SHA-256 of the config's tables as used (every ``"auto"`` value
resolved), written as canonical JSON (sorted keys, no spaces): two configs that plan the same
scan hash alike whatever their files' layout, comments or key order. The plan id joins that
hash with the pipescan version, so a plan of the same config by another version has another
id. A report that already carries ``run_id``, ``version`` or ``config_hash`` keeps its own.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping

__all__ = ["HASH_CHARS", "config_hash", "plan_identity"]

#: Hex digits of the hashes shown and stored (64 bits: no collision in any plant's weld list).
HASH_CHARS = 16


def _canonical(value: object) -> str:
    """Canonical JSON of ``value``: sorted keys, no spaces, numbers as Python writes them."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), default=str,
                      allow_nan=True)  # fmt: skip


def config_hash(tables: Mapping[str, object]) -> str:
    """The hash of a config's tables (``{table: {key: value}}``), ``HASH_CHARS`` hex digits."""
    digest = hashlib.sha256(_canonical(dict(tables)).encode("utf-8")).hexdigest()
    return digest[:HASH_CHARS]


def plan_identity(report: Mapping[str, object], tables: Mapping[str, object]) -> dict[str, str]:
    """``{run_id, version, config_hash}`` of a plan.

    Parameters
    ----------
    report : mapping
        The plan's ``report.json`` object; its own ``run_id``, ``version`` and ``config_hash``
        are kept where present.
    tables : mapping
        The config's tables as used (the report's inputs), for the hash when the report has
        none.
    """
    from pipescan.version import __version__

    version = str(report.get("version") or __version__)
    chash = str(report.get("config_hash") or config_hash(tables))
    run_id = report.get("run_id")
    if not run_id:
        run_id = hashlib.sha256(f"{chash}:{version}".encode()).hexdigest()[:12]
    return {"run_id": str(run_id), "version": version, "config_hash": chash}
