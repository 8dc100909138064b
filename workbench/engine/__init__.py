"""The engine: building compiled flights from a case and flying them."""
