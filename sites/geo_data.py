"""The world the offline web sells: cities with their region, aliases, airports and travel traits.

Why a table in code: the inventory is generated from it with a seed, and the
task generator, the pages and the oracle must all agree on one canonical
spelling per city (the oracle reports it, constraints compare against it).

Columns: name | country | region | region code | lat | lon | airports (code:name,
first is the main one) | metro code | aliases (;) | tags (ski, beach, rail, cabin, city)
"""

from __future__ import annotations

_ROWS = """
New York|United States|New York|NY|40.71|-74.01|JFK:John F. Kennedy International,LGA:LaGuardia,EWR:Newark Liberty|NYC|NYC;New York City;Manhattan;NY City;Big Apple|city,rail
Los Angeles|United States|California|CA|34.05|-118.24|LAX:Los Angeles International||LA;L.A.|city,beach
Chicago|United States|Illinois|IL|41.88|-87.63|ORD:O'Hare International,MDW:Midway|CHI|Chi-town|city,rail
San Francisco|United States|California|CA|37.77|-122.42|SFO:San Francisco International||SF;San Fran|city
Miami|United States|Florida|FL|25.76|-80.19|MIA:Miami International||Miami Beach|city,beach
Orlando|United States|Florida|FL|28.54|-81.38|MCO:Orlando International|||city
Las Vegas|United States|Nevada|NV|36.17|-115.14|LAS:Harry Reid International||Vegas|city
Seattle|United States|Washington|WA|47.61|-122.33|SEA:Seattle-Tacoma International|||city
Boston|United States|Massachusetts|MA|42.36|-71.06|BOS:Logan International|||city,rail
Washington|United States|District of Columbia|DC|38.91|-77.04|IAD:Dulles International,DCA:Reagan National|WAS|Washington DC;Washington D.C.;DC;D.C.|city,rail
Atlanta|United States|Georgia|GA|33.75|-84.39|ATL:Hartsfield-Jackson International||ATL|city
Denver|United States|Colorado|CO|39.74|-104.99|DEN:Denver International|||city
Dallas|United States|Texas|TX|32.78|-96.80|DFW:Dallas/Fort Worth International||DFW|city
Houston|United States|Texas|TX|29.76|-95.37|IAH:George Bush Intercontinental|||city
Austin|United States|Texas|TX|30.27|-97.74|AUS:Austin-Bergstrom International|||city
Nashville|United States|Tennessee|TN|36.16|-86.78|BNA:Nashville International||Music City|city
New Orleans|United States|Louisiana|LA|29.95|-90.07|MSY:Louis Armstrong International||NOLA|city
San Diego|United States|California|CA|32.72|-117.16|SAN:San Diego International|||city,beach
Phoenix|United States|Arizona|AZ|33.45|-112.07|PHX:Sky Harbor International|||city
Portland|United States|Oregon|OR|45.52|-122.68|PDX:Portland International||Portland Oregon|city
Philadelphia|United States|Pennsylvania|PA|39.95|-75.17|PHL:Philadelphia International||Philly|city,rail
Honolulu|United States|Hawaii|HI|21.31|-157.86|HNL:Daniel K. Inouye International||Oahu;Waikiki|beach
Aspen|United States|Colorado|CO|39.19|-106.82|ASE:Aspen/Pitkin County|||ski,cabin
Vail|United States|Colorado|CO|39.64|-106.37|EGE:Eagle County Regional|||ski,cabin
Park City|United States|Utah|UT|40.65|-111.50||||ski,cabin
Salt Lake City|United States|Utah|UT|40.76|-111.89|SLC:Salt Lake City International||SLC|city
South Lake Tahoe|United States|California|CA|38.94|-119.98|||Lake Tahoe;Tahoe|ski,cabin,beach
Jackson|United States|Wyoming|WY|43.48|-110.76|JAC:Jackson Hole||Jackson Hole|ski,cabin
Key West|United States|Florida|FL|24.56|-81.78|EYW:Key West International|||beach
Savannah|United States|Georgia|GA|32.08|-81.09|SAV:Savannah/Hilton Head International|||city
Charleston|United States|South Carolina|SC|32.78|-79.93|CHS:Charleston International|||city,beach
Sedona|United States|Arizona|AZ|34.87|-111.76||||cabin
Napa|United States|California|CA|38.30|-122.29|||Napa Valley|cabin
Myrtle Beach|United States|South Carolina|SC|33.69|-78.89|MYR:Myrtle Beach International|||beach
Gatlinburg|United States|Tennessee|TN|35.71|-83.51|||Smoky Mountains|cabin
Big Bear Lake|United States|California|CA|34.24|-116.91|||Big Bear|ski,cabin
Santa Fe|United States|New Mexico|NM|35.69|-105.94|SAF:Santa Fe Regional|||city
Asheville|United States|North Carolina|NC|35.60|-82.55|AVL:Asheville Regional|||cabin
Palm Springs|United States|California|CA|33.83|-116.55|PSP:Palm Springs International|||beach
Minneapolis|United States|Minnesota|MN|44.98|-93.27|MSP:Minneapolis-Saint Paul International|||city
Toronto|Canada|Ontario|ON|43.65|-79.38|YYZ:Pearson International|YTO||city,rail
Vancouver|Canada|British Columbia|BC|49.28|-123.12|YVR:Vancouver International|||city
Montreal|Canada|Quebec|QC|45.50|-73.57|YUL:Trudeau International|YMQ|Montréal|city,rail
Whistler|Canada|British Columbia|BC|50.12|-122.95||||ski,cabin
Banff|Canada|Alberta|AB|51.18|-115.57||||ski,cabin
Quebec City|Canada|Quebec|QC|46.81|-71.21|YQB:Jean Lesage International||Québec City;Quebec|city,rail
Mexico City|Mexico|Mexico City|CDMX|19.43|-99.13|MEX:Benito Juárez International||CDMX;Ciudad de Mexico|city
Cancun|Mexico|Quintana Roo|QROO|21.16|-86.85|CUN:Cancún International||Cancún|beach
Tulum|Mexico|Quintana Roo|QROO|20.21|-87.47||||beach
London|United Kingdom|England|ENG|51.51|-0.13|LHR:Heathrow,LGW:Gatwick|LON||city,rail
Manchester|United Kingdom|England|ENG|53.48|-2.24|MAN:Manchester Airport|||city,rail
Edinburgh|United Kingdom|Scotland|SCT|55.95|-3.19|EDI:Edinburgh Airport|||city,rail
Dublin|Ireland|Leinster|L|53.35|-6.26|DUB:Dublin Airport|||city,rail
Paris|France|Ile-de-France|IDF|48.86|2.35|CDG:Charles de Gaulle,ORY:Orly|PAR||city,rail
Nice|France|Provence-Alpes-Cote d'Azur|PAC|43.70|7.27|NCE:Nice Cote d'Azur|||beach,rail
Lyon|France|Auvergne-Rhone-Alpes|ARA|45.76|4.84|LYS:Lyon-Saint Exupery|||city,rail
Chamonix|France|Auvergne-Rhone-Alpes|ARA|45.92|6.87|||Chamonix-Mont-Blanc|ski,cabin,rail
Rome|Italy|Lazio|LAZ|41.90|12.50|FCO:Fiumicino|ROM|Roma|city,rail
Milan|Italy|Lombardy|LOM|45.46|9.19|MXP:Malpensa|MIL|Milano|city,rail
Venice|Italy|Veneto|VEN|45.44|12.32|VCE:Marco Polo|||city,rail
Florence|Italy|Tuscany|TOS|43.77|11.26|FLR:Peretola||Firenze|city,rail
Barcelona|Spain|Catalonia|CAT|41.39|2.17|BCN:El Prat|||city,beach,rail
Madrid|Spain|Community of Madrid|MD|40.42|-3.70|MAD:Barajas|||city,rail
Seville|Spain|Andalusia|AN|37.39|-5.98|SVQ:San Pablo||Sevilla|city,rail
Palma|Spain|Balearic Islands|IB|39.57|2.65|PMI:Palma de Mallorca||Mallorca;Palma de Mallorca;Majorca|beach
Lisbon|Portugal|Lisbon|LIS|38.72|-9.14|LIS:Humberto Delgado||Lisboa|city,beach,rail
Porto|Portugal|Norte|NOR|41.16|-8.63|OPO:Francisco Sa Carneiro||Oporto|city,rail
Amsterdam|Netherlands|North Holland|NH|52.37|4.90|AMS:Schiphol|||city,rail
Brussels|Belgium|Brussels|BRU|50.85|4.35|BRU:Brussels Airport||Bruxelles|city,rail
Berlin|Germany|Berlin|BE|52.52|13.40|BER:Brandenburg|||city,rail
Munich|Germany|Bavaria|BY|48.14|11.58|MUC:Munich Airport||Munchen;München|city,rail
Frankfurt|Germany|Hesse|HE|50.11|8.68|FRA:Frankfurt Airport|||city,rail
Vienna|Austria|Vienna|W|48.21|16.37|VIE:Vienna International||Wien|city,rail
Salzburg|Austria|Salzburg|S|47.81|13.04|SZG:Salzburg Airport|||city,rail
Innsbruck|Austria|Tyrol|T|47.27|11.40|INN:Innsbruck Airport|||ski,cabin,rail
Zurich|Switzerland|Zurich|ZH|47.38|8.54|ZRH:Zurich Airport||Zürich|city,rail
Geneva|Switzerland|Geneva|GE|46.20|6.14|GVA:Geneva Airport||Genève|city,rail
Zermatt|Switzerland|Valais|VS|46.02|7.75||||ski,cabin,rail
Prague|Czech Republic|Prague|PR|50.08|14.44|PRG:Vaclav Havel||Praha|city,rail
Budapest|Hungary|Budapest|BU|47.50|19.04|BUD:Ferenc Liszt International|||city,rail
Krakow|Poland|Lesser Poland|MA|50.06|19.94|KRK:John Paul II International||Kraków;Cracow|city,rail
Copenhagen|Denmark|Capital Region|H|55.68|12.57|CPH:Kastrup||København|city,rail
Stockholm|Sweden|Stockholm|AB|59.33|18.07|ARN:Arlanda|STO||city,rail
Oslo|Norway|Oslo|OS|59.91|10.75|OSL:Gardermoen|||city,rail
Reykjavik|Iceland|Capital Region|CR|64.15|-21.94|KEF:Keflavik International||Reykjavík|city
Athens|Greece|Attica|AT|37.98|23.73|ATH:Eleftherios Venizelos||Athina|city,beach
Santorini|Greece|South Aegean|SA|36.39|25.46|JTR:Santorini (Thira)||Thira;Fira|beach
Dubrovnik|Croatia|Dubrovnik-Neretva|DN|42.65|18.09|DBV:Dubrovnik Airport|||beach
Istanbul|Turkey|Istanbul|IST|41.01|28.98|IST:Istanbul Airport||Constantinople|city
Tokyo|Japan|Tokyo|13|35.68|139.69|HND:Haneda,NRT:Narita|TYO||city,rail
Kyoto|Japan|Kyoto|26|35.01|135.77||||city,rail
Osaka|Japan|Osaka|27|34.69|135.50|KIX:Kansai International|OSA||city,rail
Niseko|Japan|Hokkaido|01|42.80|140.69||||ski,cabin
Seoul|South Korea|Seoul|11|37.57|126.98|ICN:Incheon International|SEL||city,rail
Singapore|Singapore|Singapore|SG|1.35|103.82|SIN:Changi|||city
Bangkok|Thailand|Bangkok|10|13.76|100.50|BKK:Suvarnabhumi|||city
Phuket|Thailand|Phuket|83|7.88|98.39|HKT:Phuket International|||beach
Bali|Indonesia|Bali|BA|-8.65|115.22|DPS:Ngurah Rai International||Denpasar;Ubud|beach
Hong Kong|China|Hong Kong|HK|22.32|114.17|HKG:Hong Kong International||HK|city
Hanoi|Vietnam|Hanoi|HN|21.03|105.85|HAN:Noi Bai International||Ha Noi|city
Dubai|United Arab Emirates|Dubai|DU|25.20|55.27|DXB:Dubai International|||city,beach
Sydney|Australia|New South Wales|NSW|-33.87|151.21|SYD:Kingsford Smith|||city,beach
Melbourne|Australia|Victoria|VIC|-37.81|144.96|MEL:Tullamarine|||city
Auckland|New Zealand|Auckland|AUK|-36.85|174.76|AKL:Auckland Airport|||city
Queenstown|New Zealand|Otago|OTA|-45.03|168.66|ZQN:Queenstown Airport|||ski,cabin
Rio de Janeiro|Brazil|Rio de Janeiro|RJ|-22.91|-43.17|GIG:Galeao International||Rio|city,beach
Buenos Aires|Argentina|Buenos Aires|BA|-34.60|-58.38|EZE:Ezeiza International|||city
Lima|Peru|Lima|LIM|-12.05|-77.04|LIM:Jorge Chavez International|||city
Cusco|Peru|Cusco|CUS|-13.53|-71.97|CUZ:Alejandro Velasco Astete||Cuzco|city
Cape Town|South Africa|Western Cape|WC|-33.92|18.42|CPT:Cape Town International|||city,beach
Marrakech|Morocco|Marrakesh-Safi|MS|31.63|-7.99|RAK:Menara||Marrakesh|city
Cairo|Egypt|Cairo|C|30.04|31.24|CAI:Cairo International|||city
"""

CONTINENT = {
    "United States": "na", "Canada": "na", "Mexico": "na",
    "United Kingdom": "eu", "Ireland": "eu", "France": "eu", "Italy": "eu", "Spain": "eu", "Portugal": "eu",
    "Netherlands": "eu", "Belgium": "eu", "Germany": "eu", "Austria": "eu", "Switzerland": "eu",
    "Czech Republic": "eu", "Hungary": "eu", "Poland": "eu", "Denmark": "eu", "Sweden": "eu", "Norway": "eu",
    "Greece": "eu", "Croatia": "eu", "Turkey": "eu", "Iceland": "is",
    "Japan": "jp", "South Korea": "kr", "Singapore": "sea", "Thailand": "sea", "Indonesia": "id", "China": "sea",
    "Vietnam": "sea", "United Arab Emirates": "me", "Australia": "au", "New Zealand": "nz",
    "Brazil": "sa", "Argentina": "sa", "Peru": "sa", "South Africa": "af", "Morocco": "af", "Egypt": "af",
}


def city_rows() -> list[dict]:
    """The parsed table, in file order (ids follow it, starting at 101)."""
    out = []
    for i, line in enumerate(ln for ln in _ROWS.strip().splitlines() if ln.strip()):
        parts = line.split("|")
        parts += [""] * (10 - len(parts))
        name, country, region, rcode, lat, lon, airports, metro, aliases, tags = parts[:10]
        aps = []
        for a in filter(None, airports.split(",")):
            code, _, apname = a.partition(":")
            aps.append((code.strip(), apname.strip()))
        out.append(
            {
                "id": 101 + i,
                "name": name,
                "country": country,
                "region": region,
                "region_code": rcode,
                "lat": float(lat),
                "lon": float(lon),
                "airports": aps,
                "metro": metro or (aps[0][0] if aps else ""),
                "aliases": [a for a in aliases.split(";") if a],
                "tags": set(filter(None, tags.split(","))) or {"city"},
                "continent": CONTINENT[country],
            }
        )
    return out
