"""Each lecture's scenes and gallery figures, one module (or subpackage) per lecture."""
