"""sim stage of gracelang (see DESIGN.md §2)."""
