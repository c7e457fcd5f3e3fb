"""Whisper's text tokenizer, repaired.

The ``tokenizer.json`` shipped with the faster-whisper base model (the
packaged weights are byte for byte upstream) lacks the first BPE merge of
Whisper's GPT-2 vocabulary, "Ġ t". Every word starting with "t" after a space
is then split: " the" -> "Ġ" + "the" (ids 220, 3322) instead of "Ġthe" (264),
" to", " table", " tall", " toy" likewise. Whisper itself never writes those
splits, so the vocabulary prompt ("... to the left of it") reached the decoder
as odd token sequences, and any text scored by teacher forcing (``acoustic.py``)
would be scored in a tokenization the model was not trained on.

``repair_tokenizer`` puts the merge back at rank 0 (where GPT-2 has it) when
it is missing and the merged token is in the vocabulary; a tokenizer that has
it is returned unchanged.
"""

from __future__ import annotations

import json
import logging
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from tokenizers import Tokenizer as HFTokenizer

log = logging.getLogger(__name__)

MISSING_MERGE = ("Ġ", "t")


def repair_tokenizer(hf_tokenizer: HFTokenizer) -> HFTokenizer:
    """A ``tokenizers.Tokenizer`` with GPT-2's first merge ("Ġ t") restored if it was lost."""
    from tokenizers import Tokenizer  # deferred with faster-whisper (whisper.py), whose model it serves

    spec = json.loads(hf_tokenizer.to_str())
    model = spec.get("model", {})
    merges = model.get("merges")
    if model.get("type") != "BPE" or not merges or "".join(MISSING_MERGE) not in model.get("vocab", {}):
        return hf_tokenizer
    as_list = isinstance(merges[0], list)
    wanted = list(MISSING_MERGE) if as_list else " ".join(MISSING_MERGE)
    if any(m == wanted for m in merges):
        return hf_tokenizer
    merges.insert(0, wanted)
    log.info("Whisper tokenizer lacked the merge %r; restored at rank 0", " ".join(MISSING_MERGE))
    return Tokenizer.from_str(json.dumps(spec))
