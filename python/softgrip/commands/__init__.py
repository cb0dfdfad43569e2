"""Subcommands of ``softgrip`` that live in their own modules (see softgrip.cli)."""
