# All 16 tracks of one radar cycle. header.stamp: receive time of the cycle's last TRACK_A frame.
Header header
RadarTrack[] tracks
