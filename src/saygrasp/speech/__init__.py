"""speech stage: audio loading and checks, voice-activity trimming, the Whisper recogniser.

Public API::

    load_audio(path_or_array, sample_rate=None) -> Audio
    Recognizer(model=None, read_command=saygrasp.language.parse).transcribe(audio, prompt=None, language=None) -> Transcript
    vocabulary_prompt(library, language="en") -> str; vocabulary_prompts(library) -> {"en": .., "zh": ..}
    tts.speak(text, out_path, voice="en-us", speed=160) -> Path
"""

from saygrasp.speech.audio import Audio, load_audio, record, record_microphone
from saygrasp.speech.recognizer import Recognizer
from saygrasp.speech.transcript import Transcript, to_simplified
from saygrasp.speech.vocabulary import vocabulary_prompt, vocabulary_prompts

__all__ = [
    "Audio", "load_audio", "record", "record_microphone", "Recognizer", "Transcript",
    "to_simplified", "vocabulary_prompt", "vocabulary_prompts",
]
