# ruff on every commit: `pre-commit install` once (pre-commit is not a
# project dependency).  The hooks run the ruff pinned in environment.txt
# from the project's venv, so nothing is downloaded.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: .venv/bin/ruff check --fix
        language: system
        types_or: [python, pyi]
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/ruff format
        language: system
        types_or: [python, pyi]
