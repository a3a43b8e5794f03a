"""Visual manipulation with legs: the whole system composed from legsim, legctl, ptreg and pcpolicy."""

__version__ = "0.1.43"

__all__ = ["__version__"]
