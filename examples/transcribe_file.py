"""Transcribe a recording offline with Whisper (faster-whisper, the packaged base model) and parse it.

    python examples/transcribe_file.py [FILE.wav]     # default: the bundled demo recording

Shows the speech stage: the audio is loaded and checked, the recogniser is prompted with the
object library's vocabulary, its readings are corrected against the commands the library allows, and
the transcript goes to the parser.
"""

from __future__ import annotations

import json
import sys
from importlib import resources
from pathlib import Path

from saygrasp.language.parse import parse
from saygrasp.objects.library import ObjectLibrary
from saygrasp.speech.audio import load_audio
from saygrasp.speech.recognizer import Recognizer
from saygrasp.speech.vocabulary import vocabulary_prompts

DEMO_WAV = Path(str(resources.files("saygrasp.assets").joinpath("demo_command.wav")))


def main(path: Path) -> int:
    library = ObjectLibrary.builtin()
    audio = load_audio(path)  # a missing, silent or corrupt file is refused here, before the model loads
    recognizer = Recognizer(read_command=parse)  # readings are judged by how they parse against the library
    transcript = recognizer.transcribe(audio, prompt=vocabulary_prompts(library), library=library)
    print(f"transcript: {transcript.text!r} ({transcript.language}, confidence {transcript.confidence:.2f}, "
          f"status {transcript.status})")
    if not transcript.ok:
        print(f"not understood: {transcript.message}", file=sys.stderr)
        return 1
    command = parse(transcript.text, library, language=transcript.language)
    print(json.dumps(command.to_dict(), ensure_ascii=False, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1]) if len(sys.argv) > 1 else DEMO_WAV))
