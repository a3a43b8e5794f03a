"""Point-cloud processing and registration (ICP, FPFH, KISS-ICP, RPM-Net, multi-hypothesis)."""

__version__ = "0.1.0"

__all__ = ["__version__"]
