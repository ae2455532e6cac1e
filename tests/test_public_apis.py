"""The library and scripts use other libraries' public APIs only.

Every attribute access ``x._name`` on an object other than ``self``/``cls`` is listed
here with its reason; a new one fails this test until it is justified or removed.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: (file, object, attribute): why it is allowed.
ALLOWED = {
    ("hps_gym/_numba_cache.py", "kernel", "_cache"):
        "numba has no public cache-key API; tests/test_numba_cache.py fails loudly if gone",
    ("hps_gym/_numba_cache.py", "holder", "_source_stamp"):
        "as above (numba's cache file stamp)",
    ("hps_gym/bench/vector.py", "env", "_core"): "hps-gym's own env internals",
    ("hps_gym/bench/kernel_timing.py", "v", "_core"): "hps-gym's own env internals",
    ("hps_gym/bench/single.py", "real", "_row"): "hps-gym's own env internals",
    ("agents/residual.py", "Call", "_setup_model"):
        "SB3's hook for algorithm subclasses (sb3-contrib's algorithms extend it the same "
        "way): ResidualTD3 calls the parent's, then zeroes the actor's last layer",
    ("agents/residual.py", "Call", "_sample_action"):
        "SB3's hook for algorithm subclasses: ResidualTD3 calls the parent's with "
        "learning_starts 0, so exploration is the law plus noise, never uniform corrections",
    ("agents/residual_sbx.py", "Call", "_setup_model"):
        "the same SB3 hook, which SBX's algorithms keep: ResidualSbxTD3 calls the parent's, "
        "then zeroes the new actor's last layer (a loaded model keeps its saved actor)",
    ("agents/residual_sbx.py", "Call", "_sample_action"):
        "the same SB3 hook as ResidualTD3's, on SBX's TD3",
}


def _private_accesses() -> set[tuple[str, str, str]]:
    found = set()
    for folder in ("hps_gym", "agents", "scripts"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            for node in ast.walk(ast.parse(path.read_text())):
                if not (isinstance(node, ast.Attribute) and node.attr.startswith("_")
                        and not node.attr.startswith("__")):
                    continue
                value = node.value
                owner = value.id if isinstance(value, ast.Name) else type(value).__name__
                if owner not in ("self", "cls"):
                    found.add((path.relative_to(ROOT).as_posix(), owner, node.attr))
    return found


def test_no_private_attributes_of_other_objects_beyond_the_listed_ones():
    found = _private_accesses()
    assert found - set(ALLOWED) == set(), "private attribute access; justify it in ALLOWED"
    assert set(ALLOWED) - found == set(), "ALLOWED lists an access that is gone"
