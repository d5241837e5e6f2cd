"""Seeds derived from names and numbers, the same on every machine and Python version.

``derive_seed(*parts)`` = the first 8 bytes (little endian) of SHA-256 over the parts' text
joined by U+001F, shifted right by one bit: a non-negative 63-bit integer. Used for

- run seeds of a sweep: ``derive_seed("run", sweep_seed, point_key, repeat)``, where
  ``point_key`` is the grid point's swept values as sorted JSON (so extending or reordering a
  grid keeps the seeds of the points already run);
- bed seeds of a sweep: ``derive_seed("bed", sweep_seed, repeat)`` (every grid point of one
  repeat shares its bed, deposited once);
- the streams of one run: ``derive_seed(purpose, run_seed)`` with purpose ``"bed"`` (when
  bed.seed is not given), ``"block"`` (block shape and orientation), ``"breakage"``.
"""
from __future__ import annotations

import hashlib

_SEPARATOR = "\x1f"


def derive_seed(*parts) -> int:
    """A 63-bit seed from ``parts`` (their ``str``), by SHA-256; see the module doc."""
    text = _SEPARATOR.join(str(p) for p in parts)
    digest = hashlib.sha256(text.encode()).digest()
    return int.from_bytes(digest[:8], "little") >> 1


__all__ = ["derive_seed"]
