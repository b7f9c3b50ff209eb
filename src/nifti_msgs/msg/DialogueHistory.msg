# The last turns of the dialogue, both speakers, oldest first (bounded by the dialogue node's ~history_size).
Header header
DialogueTurn[] turns
