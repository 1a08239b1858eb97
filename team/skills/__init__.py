"""Low-level skills that turn a world-model state and a goal into one server command string."""
