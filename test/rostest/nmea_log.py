"""Synthetic NMEA 0183 logs for the gpsd tests: an RTK drive along a cotton row.

Each sentence carries a valid checksum.  `drive()` yields (phase, [sentences]) once per simulated
second: GGA (fix quality 4 = RTK fixed, 5 = RTK float, 0 = none), RMC (date and time), GST
(error estimates, so that gpsd reports epx/epy/epv from the receiver rather than from DOP).
"""
import math

ORIGIN_LAT = 33.5806   # a cotton field near Lubbock, TX [deg]
ORIGIN_LON = -101.8553
EARTH_R = 6378137.0


def checksum(body):
    c = 0
    for ch in body:
        c ^= ord(ch)
    return '%02X' % c


def sentence(body):
    return '$%s*%s\r\n' % (body, checksum(body))


def _lat(lat):
    a = abs(lat)
    d = int(a)
    return '%02d%010.7f' % (d, (a - d) * 60.0), 'N' if lat >= 0 else 'S'


def _lon(lon):
    a = abs(lon)
    d = int(a)
    return '%03d%010.7f' % (d, (a - d) * 60.0), 'E' if lon >= 0 else 'W'


def gga(t, lat, lon, alt, quality, sats=14, hdop=0.7):
    hh, mm, ss = int(t // 3600) % 24, int(t // 60) % 60, t % 60
    stamp = '%02d%02d%05.2f' % (hh, mm, ss)
    if quality == 0:
        return sentence('GPGGA,%s,,,,,0,00,99.9,,M,,M,,' % stamp)
    la, ns = _lat(lat)
    lo, ew = _lon(lon)
    age = '1.0' if quality in (2, 4, 5) else ''
    station = '0001' if quality in (2, 4, 5) else ''
    return sentence('GPGGA,%s,%s,%s,%s,%s,%d,%02d,%.1f,%.3f,M,-24.000,M,%s,%s' %
                    (stamp, la, ns, lo, ew, quality, sats, hdop, alt, age, station))


def rmc(t, lat, lon, speed_mps, course_deg, valid=True, date='171226'):
    hh, mm, ss = int(t // 3600) % 24, int(t // 60) % 60, t % 60
    stamp = '%02d%02d%05.2f' % (hh, mm, ss)
    if not valid:
        return sentence('GPRMC,%s,V,,,,,,,%s,,,N' % (stamp, date))
    la, ns = _lat(lat)
    lo, ew = _lon(lon)
    return sentence('GPRMC,%s,A,%s,%s,%s,%s,%.3f,%.1f,%s,,,%s' %
                    (stamp, la, ns, lo, ew, speed_mps / 0.514444, course_deg, date, 'R'))


def gst(t, sigma_lat, sigma_lon, sigma_alt):
    hh, mm, ss = int(t // 3600) % 24, int(t // 60) % 60, t % 60
    stamp = '%02d%02d%05.2f' % (hh, mm, ss)
    return sentence('GPGST,%s,%.3f,%.3f,%.3f,0.0,%.3f,%.3f,%.3f' %
                    (stamp, sigma_lat, sigma_lat, sigma_lon, sigma_lat, sigma_lon, sigma_alt))


GARBAGE = [
    '$GPGGA,garbage,,,*00\r\n',                                  # bad checksum
    '\x00\xff\xfe binary noise \x13\x37\r\n',
    '$GPGGA,120000.00,3334.8360000,N,10151.3180000,W,4,14,0.7,1000.0,M,-24,M,1.0,0001*FF\r\n',
    'hello world\r\n',
    '$GPXYZ,1,2,3*%s\r\n' % checksum('GPXYZ,1,2,3'),              # unknown sentence, valid sum
]


def drive(phases, t0=43200.0, speed=0.5):
    """Yield (phase_name, [sentences]) per second; `phases` = [(name, quality, seconds)].
    quality: 4 RTK fixed, 5 RTK float, 1 single, 0 outage (no fix), -1 silence,
    'garbage' = garbage lines between valid RTK fixes."""
    t, x = t0, 0.0
    for name, quality, seconds in phases:
        for _ in range(int(seconds)):
            lat = ORIGIN_LAT
            lon = ORIGIN_LON + math.degrees(x / (EARTH_R * math.cos(math.radians(ORIGIN_LAT))))
            alt = 1000.0
            out = []
            if quality == 'garbage':
                out += GARBAGE
                q = 4
            else:
                q = quality
            if q == -1:
                out = []
            elif q == 0:
                out += [gga(t, lat, lon, alt, 0), rmc(t, lat, lon, 0.0, 0.0, valid=False)]
            else:
                sig = {4: 0.012, 5: 0.25, 2: 0.6, 1: 1.5}[q]
                out += [gga(t, lat, lon, alt, q), rmc(t, lat, lon, speed, 90.0),
                        gst(t, sig, sig, 2.0 * sig)]
            yield name, out
            t += 1.0
            x += speed
