"""File writing helpers shared by every stage (atomic writes)."""
from .atomic import atomic_write_text, atomic_write_bytes, atomic_path

__all__ = ["atomic_write_text", "atomic_write_bytes", "atomic_path"]
