"""``python -m lc_common.contract``: the QoS list and the topic table of docs/interfaces.md."""
from .doc import markdown_qos, markdown_table

print(markdown_qos())
print(markdown_table(), end="")
