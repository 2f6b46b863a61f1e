"""cleft: will this lobed superpressure balloon deploy, or can it stay clefted?"""

from ._cleft import __version__

__all__ = ["__version__"]
