"""geomgen serve: the interactive design page and its JSON API (see app.py and command.py)."""
