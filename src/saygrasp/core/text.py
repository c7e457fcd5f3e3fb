"""English word tokens, the one definition every stage shares.

A word is a run of letters with at most one clitic after an apostrophe
("don't", "mug's"), or a number with an optional ordinal suffix ("2nd").
The language stage splits clitics off after expanding contractions
(``language.tokens_en``); speech keeps them ("n't" is a negation).
"""

from __future__ import annotations

import re

# Lower-case only: ``words_en`` lowers the text first.
WORD_EN = re.compile(r"[a-z]+(?:'[a-z]+)?|[0-9]+(?:st|nd|rd|th)?")
# The same words, and the punctuation that ends a clause.
WORD_OR_PUNCTUATION_EN = re.compile(WORD_EN.pattern + r"|[,.;!?]")


def words_en(text: str, punctuation: bool = False) -> list[str]:
    """The lower-cased English words of ``text`` in order (and ``, . ; ! ?`` with ``punctuation``)."""
    return (WORD_OR_PUNCTUATION_EN if punctuation else WORD_EN).findall(text.lower())
