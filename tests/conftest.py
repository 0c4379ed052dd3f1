"""Shared by every test folder: this file's folder is on ``sys.path`` (pytest's default import
mode), so helpers such as ``headless`` import by name."""
