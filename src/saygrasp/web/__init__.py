"""``saygrasp serve``'s web front end: a FastAPI app over one session engine thread (``web.engine``),
the encoding of its arrays for the page (``web.encode``), the checks on what the browser sends
(``web.inputs``), the clickable answers (``web.answers``) and the page itself (``static/``)."""
