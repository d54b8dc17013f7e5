"""Files and the text in them, as the command line takes them from a user: numbers in plain decimal
notation (:mod:`.plain_numbers`), input files read with a size, type and nesting limit (:mod:`.reading`) and
output files written atomically (:mod:`.writing`).

Standard library only, and on the lowest floor: every group may use them, and :mod:`.plain_numbers` is packed
into the road FMU beside the profile reader that uses it.
"""
