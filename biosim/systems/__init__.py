"""One subpackage per paper system: params, builder, controllers, checks and tests side by side."""
