"""Exporters: scene directories -> the layouts other people's training code reads (see docs/formats.md)."""
