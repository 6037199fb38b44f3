"""Verification of generated modules against an independent reference before they ship
(``checks``): the reference each description format supplies."""
