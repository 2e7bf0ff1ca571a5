"""Validation runs too long for the test suite: each module is a script that prints what
docs/validation.md quotes (`python -m tests.validation.<name>`)."""
