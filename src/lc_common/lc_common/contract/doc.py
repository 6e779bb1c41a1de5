"""The generated tables of docs/interfaces.md (tests check the file holds exactly these)."""
from __future__ import annotations


from .topics import QOS_TEXT, TOPICS


# -- docs/interfaces.md ------------------------------------------------------------------
def markdown_table() -> str:
    """The topic table of docs/interfaces.md (tests/unit/lc_common/test_contract.py checks the file holds exactly this)."""
    rows = ["| topic | type | publisher | frame | content and units | rate | QoS |",
            "|---|---|---|---|---|---|---|"]
    for t in TOPICS:
        short = t.type.replace("/msg/", "/")
        rows.append(f"| `{t.name}` | {short} | {t.publisher} | {t.frame} | {t.content} | {t.rate} | {t.qos} |")
    return "\n".join(rows) + "\n"


def markdown_qos() -> str:
    return "".join(f"- **{k}**: {v}.\n" for k, v in QOS_TEXT.items())
