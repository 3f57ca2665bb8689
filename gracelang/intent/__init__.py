"""intent stage: what the user wants, read from a sentence ("hand over the scissors").

`read_intent` dispatches to the transparent lexicon parser (default) or the optional embedding
matcher; the tasks it reports as supported are those of the task table that
`intention.region` scores (`gracelang/criteria/intention/tasks.toml`).
"""

from gracelang.intent.intent import Intent
from gracelang.intent.reader import METHODS, read_intent

__all__ = ["METHODS", "Intent", "read_intent"]
