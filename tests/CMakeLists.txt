# tests added next
